# Thesis section 8.3.1: one X80 in open terrain, starting at -45 degrees;
# the attractive flow alone turns it to the goal and slows it inside the
# goal radius (figure 8.4).
name: thesis/ch8-no-obstacles
description: one X80, no obstacles, starting at -45 deg; attractive flow only (thesis 8.3.1)
seed: 1
sim: {dt: 0.1, max_time: 120, stop: all_arrived}
world:
  bounds: {min: [-1.5, -2.5], max: [6.5, 4.5]}
goal: {position: [4, 2], tolerance: 0.1}
robots:
  - name: x80
    pose: [0, 0, -45]
controller:
  type: velocity_potential
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
