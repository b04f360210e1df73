# Thesis 9.2.2.5: a V of five through a 2.5 m passage; the leader measures it
# and the V narrows to asin((w/4)/((n-1) rho/2)) = 24.6 deg, then opens again
# once the team is through.
name: thesis/ch9-v-narrow-passage
description: "5-robot V through a narrow (2.5 m) passage: the V narrows (thesis 9.2.2.5)"
seed: 1
sim: {dt: 0.1, max_time: 150}
world:
  bounds: {min: [-1, -5], max: [16, 5]}
  obstacles:
    - rect: {min: [6, 1.25], max: [8, 5]}
    - rect: {min: [6, -5], max: [8, -1.25]}
robots:
  - name: leader
    pose: [3.0, 0, 0]
  - name: follower1
    pose: [2.35, 0.37, 0]
  - name: follower2
    pose: [2.35, -0.37, 0]
  - name: follower3
    pose: [1.70, 0.75, 0]
  - name: follower4
    pose: [1.70, -0.75, 0]
goal: {position: [13, 0], tolerance: 0.2}
controller:
  type: leader_follower
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 0.5}
formation:
  shape: v
  spacing: 0.75
  reference: predecessor
  angle_deg: 30
