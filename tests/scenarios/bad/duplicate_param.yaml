# expect: 6:22: controller.params.k_a: duplicate key 'k_a'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  params: {k_a: 0.8, k_a: 1.2}
