# expect: TODO
goal: {position: [5, 5]}
robots:
  - count: 10
    region: {min: [0, 0], max: [1, 1]}
