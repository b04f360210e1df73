# expect: 7:18: controller.params.zeta: -1 must be >= 0
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: apf
  params: {zeta: -1}
