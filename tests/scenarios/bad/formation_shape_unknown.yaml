# expect: 6:10: formation.shape: 'wedge' is not one of platoon | v | custom
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
formation:
  shape: wedge
