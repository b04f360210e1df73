# expect: 4:12: robots.0.pose.0: expected a number, not text in quotes
goal: {position: [5, 5]}
robots:
  - pose: ["1", 0, 0]
