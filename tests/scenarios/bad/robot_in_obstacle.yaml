# expect: 9:11: robots.1.pose: robot 'stuck' at (1.5, 0) overlaps an obstacle
world:
  obstacles:
    - rect: {min: [1, -1], max: [2, 1]}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - name: stuck
    pose: [1.5, 0, 0]
