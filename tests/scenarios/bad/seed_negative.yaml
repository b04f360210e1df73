# expect: 2:7: seed: expected a non-negative integer
seed: -3
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
