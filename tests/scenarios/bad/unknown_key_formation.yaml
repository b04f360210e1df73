# expect: TODO
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
formation:
  shape: v
  spacing_m: 0.75
