# Thesis 9.2.4.3 at the X80s' scale: a 1.0 m passage, room for one: the
# narrowed V would be 19.5 deg, below the 20 deg minimum, so the three go
# through in single file.
name: thesis/ch9-x80-v-very-narrow-passage
description: "three X80s at a 1.0 m passage: single file through it (thesis 9.2.4.3)"
seed: 1
sim: {dt: 0.1, max_time: 150}
world:
  bounds: {min: [-1, -5], max: [16, 5]}
  obstacles:
    - rect: {min: [6, 0.5], max: [8, 5]}
    - rect: {min: [6, -5], max: [8, -0.5]}
robots:
  - name: leader
    pose: [3.0, 0, 0]
  - name: follower1
    pose: [2.35, 0.37, 0]
  - name: follower2
    pose: [2.35, -0.37, 0]
goal: {position: [13, 0], tolerance: 0.2}
controller:
  type: leader_follower
  params: {v_max: 0.6, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 0.5}
  follower: {v_max: 1.0}
formation:
  shape: v
  spacing: 0.75
  reference: predecessor
  angle_deg: 30
