# expect: 3:1: robot: unknown key 'robot'
goal: {position: [5, 5]}
robot:
  - pose: [0, 0, 0]
robots:
  - pose: [0, 0, 0]
