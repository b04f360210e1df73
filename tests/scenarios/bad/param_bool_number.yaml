# expect: 7:16: controller.params.hold_side: expected true or false
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params:
    hold_side: 1
