# expect: 4:11: robots.0.pose: x and y must be within +-1e+06 m
goal: {position: [5, 5]}
robots:
  - pose: [1e308, 0, 0]
