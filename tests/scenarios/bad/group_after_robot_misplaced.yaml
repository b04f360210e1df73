# expect: 10:11: robots.1.pose: robot 'stuck' at (4.5, 0) overlaps an obstacle
world:
  obstacles:
    - rect: {min: [4, -1], max: [5, 1]}
goal: {position: [8, 8]}
robots:
  - count: 3
    region: {min: [0, 0], max: [3, 3]}
  - name: stuck
    pose: [4.5, 0, 0]
