# Beyond the thesis (its future work, section 11.2): the swarm through a
# concave obstacle. Eight self-organizing X80s in two ranks head for goals
# in two ranks behind a C that opens toward them (2.2 m across inside, 2 m
# deep); the attraction pulls the middle robots into the pocket. What it
# takes here is a stronger vortex: with k_t 2 the tangential flow along
# the C's walls carries them round its arms (all arrive in 107 s); with the
# Player value k_t 1 one robot stays in the pocket for the 600 s, with 1.5 all
# arrive but only after 440 s, and with 2.5 or 3 one or two stay again
# (docs/controllers.md, "self_organizing").
name: thesis/ch10-swarm-concave
description: eight self-organizing X80s round a C-shaped concave obstacle to goals behind it (beyond the thesis)
seed: 1
sim: {dt: 0.1, max_time: 600, stop: all_arrived}
world:
  bounds: {min: [-2, -3.5], max: [10, 3.5]}
  obstacles:
    - polygon: [[2.2, 1.5], [4.4, 1.5], [4.4, -1.5], [2.2, -1.5], [2.2, -1.3], [4.2, -1.3],
                [4.2, 1.3], [2.2, 1.3]]
robots:
  - {pose: [-1, -1.5, 0], goal: {position: [8.5, -1.5], tolerance: 0.2}}
  - {pose: [-1, -0.5, 0], goal: {position: [8.5, -0.5], tolerance: 0.2}}
  - {pose: [-1, 0.5, 0], goal: {position: [8.5, 0.5], tolerance: 0.2}}
  - {pose: [-1, 1.5, 0], goal: {position: [8.5, 1.5], tolerance: 0.2}}
  - {pose: [0, -1.5, 0], goal: {position: [7.5, -1.5], tolerance: 0.2}}
  - {pose: [0, -0.5, 0], goal: {position: [7.5, -0.5], tolerance: 0.2}}
  - {pose: [0, 0.5, 0], goal: {position: [7.5, 0.5], tolerance: 0.2}}
  - {pose: [0, 1.5, 0], goal: {position: [7.5, 1.5], tolerance: 0.2}}
controller:
  type: self_organizing
  params: {v_max: 0.4, k_t: 2.0}
