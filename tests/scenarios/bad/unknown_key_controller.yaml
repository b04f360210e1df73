# expect: TODO
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: velocity_potential
  parameters: {k_a: 1.0}
