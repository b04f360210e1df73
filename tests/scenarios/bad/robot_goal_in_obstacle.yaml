# expect: 7:40: robots.1.goal.position: no robot can arrive at (5, 0)
world:
  obstacles:
    - rect: {min: [4, -1], max: [6, 1]}
robots:
  - {pose: [0, 2, 0], goal: {position: [8, 2]}}
  - {pose: [0, 0, 0], goal: {position: [5, 0]}}
