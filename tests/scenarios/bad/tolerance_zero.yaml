# expect: TODO
goal: {position: [5, 5], tolerance: 0}
robots:
  - pose: [0, 0, 0]
