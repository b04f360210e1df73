# expect: 6:11: robots.0.pose: robot 'robot1' at (12, 5) overlaps an obstacle or lies outside the bounds
world:
  bounds: {min: [0, 0], max: [10, 10]}
goal: {position: [5, 5]}
robots:
  - pose: [12, 5, 0]
