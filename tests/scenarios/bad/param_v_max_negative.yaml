# expect: 6:19: controller.params.v_max: -0.4 must be > 0
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params: {v_max: -0.4}
