# expect: 4:3: robots: a formation needs a leader and at least one follower
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: leader_follower
