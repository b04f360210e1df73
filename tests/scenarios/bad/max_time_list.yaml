# expect: 3:13: sim.max_time: expected a finite number
sim:
  max_time: [60, 120]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
