# expect: TODO
world:
  obstacles:
    - rect: {min: [3, 2], max: [2, 4]}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
