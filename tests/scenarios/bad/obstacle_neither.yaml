# expect: 5:7: world.obstacles.1: an obstacle has exactly one of polygon, circle or rect
world:
  obstacles:
    - circle: {center: [3, 3], radius: 0.5}
    - {}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
