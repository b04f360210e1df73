# expect: 2:16: sim.max_tim: unknown key 'max_tim'
sim: {dt: 0.1, max_tim: 60}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
