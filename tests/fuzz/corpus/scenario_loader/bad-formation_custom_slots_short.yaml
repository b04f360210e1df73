# expect: 13:10: formation.slots: shape custom needs a slot per follower: 2 followers, 1 slots
goal: {position: [5, 5]}
robots:
  - name: leader
    pose: [0, 0, 0]
  - pose: [-1, 0.5, 0]
  - pose: [-1, -0.5, 0]
controller:
  type: leader_follower
formation:
  shape: custom
  reference: leader
  slots: [[0.75, 30]]
