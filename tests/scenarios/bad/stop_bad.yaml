# expect: TODO
sim: {stop: when_done}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
