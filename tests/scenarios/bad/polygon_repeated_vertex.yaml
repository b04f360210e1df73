# expect: 5:9: world.obstacles.0.polygon: a polygon has a repeated vertex
world:
  obstacles:
    - polygon:
        - [2, 2]
        - [4, 2]
        - [4, 4]
        - [4, 2]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
