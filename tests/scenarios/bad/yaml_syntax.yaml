# expect: 2:15: illegal map value
goal: position: [5, 5]
robots:
  - pose: [0, 0, 0]
