# Thesis section 10.3: 3 robots, each a velocity-potential navigator to which
# every other robot is an obstacle (seen by its sonars and IR), bound for one
# goal. Placed as the thesis' AutoConfig placed them: at random in the
# rectangle x in [-10, -6], y in [-4, 4], heading along x; the run stops at the
# first arrival, as the thesis' did. Parameters of appendix L.
name: thesis/ch10-swarm-3
description: self-organizing swarm of 3 robots to one goal, stopping at the first arrival (thesis 10.3)
seed: 3
sim: {dt: 0.1, max_time: 400, stop: first_arrived}
world:
  bounds: {min: [-12, -6], max: [10, 6]}
goal: {position: [8, 2], tolerance: 0.5}
robots:
  - count: 3
    region: {min: [-10, -4], max: [-6, 4]}
    yaw: 0
controller:
  type: self_organizing
  neighbours: sensed
  params: {v_max: 0.1, omega_max: 1.0, k_a: 0.5, k_n: 0.01, k_t: 0.01, k_o: 0.01,
           goal_radius: 0.8, obstacle_radius: 0.8}
