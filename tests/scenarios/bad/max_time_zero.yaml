# expect: 4:13: sim.max_time: 0 must be > 0
sim:
  dt: 0.1
  max_time: 0
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
