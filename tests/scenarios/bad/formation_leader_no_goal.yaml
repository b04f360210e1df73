# expect: 3:3: the leader 'robot1' navigates and needs a goal (or give formation.leader_motion)
robots:
  - pose: [0, 0, 0]
  - pose: [-1, 0, 0]
controller:
  type: leader_follower
