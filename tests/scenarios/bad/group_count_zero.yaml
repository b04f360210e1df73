# expect: TODO
goal: {position: [5, 5]}
robots:
  - count: 0
    region: {min: [0, 0], max: [3, 3]}
