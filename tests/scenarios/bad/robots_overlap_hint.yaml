# expect: 5:11: robots.1.pose: robot 'robot2' overlaps robot 'robot1'; the nearest free point is (0.4, 0)
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - pose: [0.2, 0, 0]
