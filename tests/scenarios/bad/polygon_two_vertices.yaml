# expect: 4:16: world.obstacles.0.polygon: a polygon needs at least 3 vertices
world:
  obstacles:
    - polygon: [[2, 2], [3, 3]]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
