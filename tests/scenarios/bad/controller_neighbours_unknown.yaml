# expect: 8:15: controller.neighbours
# expect: 9:25: controller.communication_radius: 0 must be > 0
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: self_organizing
  neighbours: telepathic
  communication_radius: 0
