# Thesis section 8.3.3: a C-shaped obstacle opening toward the robot, the
# goal behind it. The attractive flow leads the robot into the C, where the
# artificial potential field stops for good (run with
# --set controller.type=apf); the vortex takes it round the arm instead.
name: thesis/ch8-concave
description: one X80 into a C-shaped concave obstacle, goal behind it (thesis 8.3.3)
seed: 1
sim: {dt: 0.1, max_time: 300, stop: all_arrived}
world:
  bounds: {min: [-1.5, -4], max: [8.5, 4]}
  obstacles:
    # the C: back wall at x 3.8-4.0, arms 1.6 m long, 1.8 m apart inside
    - polygon: [[2.2, 1.1], [4.0, 1.1], [4.0, -1.1], [2.2, -1.1], [2.2, -0.9], [3.8, -0.9],
                [3.8, 0.9], [2.2, 0.9]]
goal: {position: [6, 0], tolerance: 0.1}
robots:
  - name: x80
    pose: [0, 0, 0]
controller:
  type: velocity_potential
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
