# expect: 4:12: robots.0.count: cannot place 10 robots in the region without overlap
goal: {position: [5, 5]}
robots:
  - count: 10
    region: {min: [0, 0], max: [1, 1]}
