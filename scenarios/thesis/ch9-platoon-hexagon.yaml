# Thesis 9.2.2.1: the leader navigates round a hexagon with the velocity
# potential; four followers keep a platoon behind it (rho_d = i * 0.75 m).
name: thesis/ch9-platoon-hexagon
description: "5-robot platoon round a hexagon behind a velocity-potential leader (thesis 9.2.2.1)"
seed: 1
sim: {dt: 0.1, max_time: 150}
world:
  bounds: {min: [-2, -4], max: [15, 4]}
  obstacles:
    - polygon: [[7.6, 0.1], [7.3, 0.62], [6.7, 0.62], [6.4, 0.1], [6.7, -0.42], [7.3, -0.42]]
robots:
  - name: leader
    pose: [3.5, 0, 0]
    goal: {position: [12, 0], tolerance: 0.2}
  - {name: follower1, pose: [2.75, 0, 0]}
  - {name: follower2, pose: [2.0, 0, 0]}
  - {name: follower3, pose: [1.25, 0, 0]}
  - {name: follower4, pose: [0.5, 0, 0]}
controller:
  type: leader_follower
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
formation:
  shape: platoon
  spacing: 0.75
  reference: predecessor
