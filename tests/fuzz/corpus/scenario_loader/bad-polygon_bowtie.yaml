# expect: 4:16: world.obstacles.0.polygon: a polygon's edges cross
world:
  obstacles:
    - polygon: [[2, 2], [6, 6], [6, 2], [2, 4]]
goal: {position: [8, 8]}
robots:
  - pose: [0, 0, 0]
