# expect: 2:7: seed: expected a whole number, not text in quotes
seed: '5'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
