# expect: 7:26: controller.params.view_half_angle_deg: 200 must be >= 0 and <= 180
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params:
    view_half_angle_deg: 200
