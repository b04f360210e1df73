# expect: TODO
world:
  obstacles:
    - polygon: [[2, 2], [4, 4], [4, 2], [2, 4]]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
