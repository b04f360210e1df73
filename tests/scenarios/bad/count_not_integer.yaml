# expect: 4:12: robots.0.count: expected a whole number >= 1
goal: {position: [5, 5]}
robots:
  - count: 2.5
    region: {min: [0, 0], max: [3, 3]}
