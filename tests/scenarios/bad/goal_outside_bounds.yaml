# expect: 4:18: goal.position: no robot can arrive at (50, 0)
world:
  bounds: {min: [-1, -1], max: [10, 1]}
goal: {position: [50, 0]}
robots:
  - pose: [0, 0, 0]
