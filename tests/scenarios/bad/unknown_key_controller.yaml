# expect: 7:3: controller.parameters: unknown key 'parameters' (expected one of: type, params, follower, neighbours, communication_radius)
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  parameters: {k_a: 1.0}
