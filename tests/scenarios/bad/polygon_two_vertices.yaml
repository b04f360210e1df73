# expect: TODO
world:
  obstacles:
    - polygon: [[2, 2], [3, 3]]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
