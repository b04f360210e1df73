# expect: TODO
world:
  bounds: {min: [0, 0], max: [10, 10]}
goal: {position: [5, 5]}
robots:
  - pose: [12, 5, 0]
