# expect: 7:3: formation.spacing_m: unknown key 'spacing_m'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
formation:
  shape: v
  spacing_m: 0.75
