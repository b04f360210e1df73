# expect: 9:5: controller.params.k_z: unknown parameter 'k_z'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  params:
    k_a: 0.8
    k_z: 1.0
