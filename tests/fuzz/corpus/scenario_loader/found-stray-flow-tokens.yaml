# expect: 3:7: sim.dt: expected a number, not te - pose: [0, 
, 0]
