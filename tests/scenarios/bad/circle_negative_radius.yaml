# expect: 4:40: world.obstacles.0.circle.radius: -0.5 must be > 0
world:
  obstacles:
    - circle: {center: [3, 3], radius: -0.5}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
