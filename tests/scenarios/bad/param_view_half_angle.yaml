# expect: TODO
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params:
    view_half_angle_deg: 200
