# Thesis section 8.3.2: a hexagon in the direct path between the start and
# the goal; the spiral vortex around the nearest reading takes the robot
# round it (figure 8.5).
name: thesis/ch8-one-obstacle
description: one X80 around a hexagon placed on its straight path (thesis 8.3.2)
seed: 1
sim: {dt: 0.1, max_time: 120, stop: all_arrived}
world:
  bounds: {min: [-1.5, -3], max: [8, 3]}
  obstacles:
    # regular hexagon, circumradius 0.6 m, centred just off the line y = 0
    - polygon: [[3.6, 0.1], [3.3, 0.62], [2.7, 0.62], [2.4, 0.1], [2.7, -0.42], [3.3, -0.42]]
goal: {position: [6, 0], tolerance: 0.1}
robots:
  - name: x80
    pose: [0, 0, 0]
controller:
  type: velocity_potential
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
