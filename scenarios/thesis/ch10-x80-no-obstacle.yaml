# Thesis section 10.4, first experiment: three X80s, side by side on an open
# floor, bound for one goal in front of the camera; each keeps a safe distance
# from the others. Parameters of appendix L; the run stops at the first
# arrival, as the experiment's code did.
name: thesis/ch10-x80-no-obstacle
description: three X80s self-organizing to one goal on an open floor (thesis 10.4, figure 10.11)
seed: 1
sim: {dt: 0.1, max_time: 200, stop: first_arrived}
world:
  bounds: {min: [-1, -2], max: [5.5, 2]}
goal: {position: [4, 0], tolerance: 0.5}
robots:
  - {name: left, pose: [0, 0.8, 0]}
  - {name: centre, pose: [0, 0, 0]}
  - {name: right, pose: [0, -0.8, 0]}
controller:
  type: self_organizing
  neighbours: sensed
  params: {v_max: 0.1, omega_max: 1.0, k_a: 0.5, k_n: 0.01, k_t: 0.01, k_o: 0.01,
           goal_radius: 0.8, obstacle_radius: 0.8}
