# expect: 4:13: robots.0.count: expected a whole number, not text in quotes
goal: {position: [5, 5]}
robots:
  - {count: "3", region: {min: [0, 0], max: [3, 3]}}
