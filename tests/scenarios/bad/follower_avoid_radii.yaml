# expect: 8:13: controller.follower: avoid_full (0.4 m) must be below avoid_radius (0.3 m)
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - pose: [-1, 0, 0]
controller:
  type: leader_follower
  follower: {avoid_full: 0.4}
