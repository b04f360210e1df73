# expect: 6:23: controller.params.hold_side: expected true or false, not text in quotes
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params: {hold_side: "true"}
