# expect: 3:7: sim.dt: expected a finite number
sim:
  dt: fast
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
