# expect: 4:7: world.obstacles.0: an obstacle has exactly one of polygon, circle or rect
world:
  obstacles:
    - circle: {center: [3, 3], radius: 0.5}
      rect: {min: [2, 2], max: [3, 3]}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
