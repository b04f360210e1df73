# expect: 3:11: world.bounds: min must be below max
world:
  bounds: {min: [0, 10], max: [10, 10]}
goal: {position: [5, 5]}
robots:
  - pose: [1, 1, 0]
