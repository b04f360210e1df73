# Thesis 9.2.4.1: three X80s in a platoon round a potted plant (a 0.25 m
# disc); the leader navigates with the velocity potential at 0.6 m/s.
name: thesis/ch9-x80-platoon-obstacle
description: "three X80s in a platoon round a potted plant, leader at 0.6 m/s (thesis 9.2.4.1)"
seed: 1
sim: {dt: 0.1, max_time: 90}
world:
  bounds: {min: [-2, -3], max: [12, 3]}
  obstacles:
    - circle: {center: [5, 0.1], radius: 0.25}
robots:
  - {name: leader, pose: [1.5, 0, 0]}
  - {name: follower1, pose: [0.85, -0.375, 0]}
  - {name: follower2, pose: [0.85, 0.375, 0]}
goal: {position: [9, 0], tolerance: 0.2}
controller:
  type: leader_follower
  params: {v_max: 0.6, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
  follower: {v_max: 1.0}
formation:
  shape: platoon
  spacing: 0.75
  reference: predecessor
