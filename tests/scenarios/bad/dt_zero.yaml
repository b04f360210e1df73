# expect: 2:11: sim.dt: 0 must be > 0 and <= 1
sim: {dt: 0}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
