# Thesis 9.1.2.4: four followers at random behind a leader driving a circle (v
# 0.4 m/s, omega 0.1 rad/s, radius 4 m) form a V, rho_d 1 m, alpha_d pi/6. The
# leader's goal is three quarters round the circle.
name: thesis/ch9-v-circle
description: "5-robot V behind a leader on a 4 m circle, rho_d 1 m, 30 deg (thesis 9.1.2.4)"
seed: 1
sim: {dt: 0.1, max_time: 120}
world:
  bounds: {min: [-1, -3], max: [18, 14]}
robots:
  - name: leader
    pose: [9, 1, 0]
    goal: {position: [5, 5], tolerance: 0.2}
  - {name: follower1, pose: [7.8, 0.2, 10]}
  - {name: follower2, pose: [7.6, 2.0, -20]}
  - {name: follower3, pose: [6.4, -0.6, 170]}
  - {name: follower4, pose: [6.2, 2.3, 45]}
controller:
  type: leader_follower
formation:
  shape: v
  spacing: 1.0
  angle_deg: 30
  reconfigure: false
  leader_motion: {v: 0.4, omega_deg: 5.7296}
  settle_time: 25
