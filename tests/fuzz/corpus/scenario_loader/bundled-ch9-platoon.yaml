# Thesis 9.1.2.3: four followers placed at random behind a leader that drives
# a straight line; rho_d = i * 1 m, alpha_d = 0. One starts facing away and
# must back up first.
name: thesis/ch9-platoon
description: "5-robot platoon behind a straight-line leader, rho_d 1 m (thesis 9.1.2.3)"
seed: 1
sim: {dt: 0.1, max_time: 90}
world:
  bounds: {min: [-4, -4], max: [22, 4]}
robots:
  - name: leader
    pose: [2, 0, 0]
    goal: {position: [19, 0], tolerance: 0.2}
  - {name: follower1, pose: [0.5, 1.2, 20]}
  - {name: follower2, pose: [-0.8, -1.0, -30]}
  - {name: follower3, pose: [-1.5, 1.6, 160]}
  - {name: follower4, pose: [-2.8, -0.4, 10]}
controller:
  type: leader_follower
formation:
  shape: platoon
  spacing: 1.0
  leader_motion: {v: 0.4, omega_deg: 0}
  settle_time: 25
