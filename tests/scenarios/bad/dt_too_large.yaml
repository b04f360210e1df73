# expect: TODO
sim: {dt: 1.5}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
