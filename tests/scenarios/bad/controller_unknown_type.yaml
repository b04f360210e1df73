# expect: 6:9: controller.type: 'pid' is not one of
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: pid
