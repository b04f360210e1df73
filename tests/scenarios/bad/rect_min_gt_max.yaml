# expect: 4:13: world.obstacles.0.rect: min must be below max
world:
  obstacles:
    - rect: {min: [3, 2], max: [2, 4]}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
