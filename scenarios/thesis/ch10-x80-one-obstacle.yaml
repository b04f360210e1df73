# Thesis section 10.4, second experiment: as the first, with a potted plant
# (a disc of 0.25 m radius) on the straight path of one robot to the goal; that
# robot goes round it and the other two adjust, the three moving round it as a
# unit (figure 10.12). Parameters of appendix L; the run stops at the first
# arrival, as the experiment's code did.
name: thesis/ch10-x80-one-obstacle
description: three X80s self-organizing round a potted plant to one goal (thesis 10.4, figure 10.12)
seed: 1
sim: {dt: 0.1, max_time: 200, stop: first_arrived}
world:
  bounds: {min: [-1, -2], max: [5.5, 2]}
  obstacles:
    - circle: {center: [2, 0.42], radius: 0.25}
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
