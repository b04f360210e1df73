# expect: TODO
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params:
    hold_side: 1
