# expect: 4:18: robots.0.pose.2: the yaw 1e+300 must be within +-10000 degrees
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 1e300]
