# Beyond the thesis (its future work, section 11.2): the swarm through a
# narrow passage. Eight self-organizing X80s in two ranks head for goals in
# two ranks beyond a 1.2 m gap between two trapezoids (the chapter 8 passage,
# wider than one robot's 0.38 m by enough for one at a time, not two abreast).
# With the Player parameters of appendix H they file through one by one, each
# yielding to the robots its sensors see (all arrive in 146 s).
name: thesis/ch10-swarm-narrow-passage
description: eight self-organizing X80s file through a 1.2 m passage (beyond the thesis)
seed: 1
sim: {dt: 0.1, max_time: 600, stop: all_arrived}
world:
  bounds: {min: [-2, -3.5], max: [10, 3.5]}
  obstacles:
    - polygon: [[2.5, 3.5], [3.5, 0.6], [4.5, 0.6], [4.5, 3.5]]
    - polygon: [[2.5, -3.5], [4.5, -3.5], [4.5, -0.6], [3.5, -0.6]]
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
  params: {v_max: 0.4}
