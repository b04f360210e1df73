# Thesis section 8.3.4: two trapezoids whose slanted faces funnel the robot
# into a 1.0 m opening (2.6 times the X80's width) with the goal beyond
# (figure 8.7). The thesis' MATLAB passage (appendix G.2) is 2.5 times as
# wide as the obstacle radius, so that a robot in the middle sees neither
# side; here rho_OR is 0.5 m for the same reason. With the Player default
# of 1 m both walls push the robot back out of the funnel.
name: thesis/ch8-narrow-passage
description: one X80 through a 1.0 m passage between two trapezoids (thesis 8.3.4)
seed: 1
sim: {dt: 0.1, max_time: 200, stop: all_arrived}
world:
  bounds: {min: [-1.5, -3], max: [9, 3]}
  obstacles:
    - polygon: [[2.5, 2.0], [3.5, 0.5], [4.5, 0.5], [4.5, 2.0]]
    - polygon: [[2.5, -2.0], [4.5, -2.0], [4.5, -0.5], [3.5, -0.5]]
goal: {position: [6.5, 0], tolerance: 0.1}
robots:
  - name: x80
    pose: [0, 0.3, 0]
controller:
  type: velocity_potential
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 0.5}
