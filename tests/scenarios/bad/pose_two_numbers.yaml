# expect: 4:11: robots.0.pose: expected a pose [x, y, yaw]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0]
