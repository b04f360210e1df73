# expect: 3:7: sim.dt: expected a number, not text in quotes
sim:
  dt: "0.1"
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
