# Beyond the thesis: the antipodal circle swap, a standard stress test of
# decentralized collision avoidance. 20 robots on a circle of radius 6 m,
# each facing the centre and bound for the opposite point (a per-robot goal),
# so all of them meet in the middle. Each is a self-organizing member that
# knows its neighbours only through its sensors, as in the thesis.
name: thesis/ch10-circle-swap-20
description: 20 robots on a circle swap to the antipodal points through the middle (beyond the thesis)
seed: 1
sim: {dt: 0.1, max_time: 600, stop: all_arrived}
world:
  bounds: {min: [-8.0, -8.0], max: [8.0, 8.0]}
robots:
  - {pose: [6.0000, 0.0000, 180.0000], goal: {position: [-6.0000, -0.0000], tolerance: 0.2}}
  - {pose: [5.7063, 1.8541, 198.0000], goal: {position: [-5.7063, -1.8541], tolerance: 0.2}}
  - {pose: [4.8541, 3.5267, 216.0000], goal: {position: [-4.8541, -3.5267], tolerance: 0.2}}
  - {pose: [3.5267, 4.8541, 234.0000], goal: {position: [-3.5267, -4.8541], tolerance: 0.2}}
  - {pose: [1.8541, 5.7063, 252.0000], goal: {position: [-1.8541, -5.7063], tolerance: 0.2}}
  - {pose: [0.0000, 6.0000, 270.0000], goal: {position: [-0.0000, -6.0000], tolerance: 0.2}}
  - {pose: [-1.8541, 5.7063, 288.0000], goal: {position: [1.8541, -5.7063], tolerance: 0.2}}
  - {pose: [-3.5267, 4.8541, 306.0000], goal: {position: [3.5267, -4.8541], tolerance: 0.2}}
  - {pose: [-4.8541, 3.5267, 324.0000], goal: {position: [4.8541, -3.5267], tolerance: 0.2}}
  - {pose: [-5.7063, 1.8541, 342.0000], goal: {position: [5.7063, -1.8541], tolerance: 0.2}}
  - {pose: [-6.0000, 0.0000, 360.0000], goal: {position: [6.0000, -0.0000], tolerance: 0.2}}
  - {pose: [-5.7063, -1.8541, 378.0000], goal: {position: [5.7063, 1.8541], tolerance: 0.2}}
  - {pose: [-4.8541, -3.5267, 396.0000], goal: {position: [4.8541, 3.5267], tolerance: 0.2}}
  - {pose: [-3.5267, -4.8541, 414.0000], goal: {position: [3.5267, 4.8541], tolerance: 0.2}}
  - {pose: [-1.8541, -5.7063, 432.0000], goal: {position: [1.8541, 5.7063], tolerance: 0.2}}
  - {pose: [-0.0000, -6.0000, 450.0000], goal: {position: [0.0000, 6.0000], tolerance: 0.2}}
  - {pose: [1.8541, -5.7063, 468.0000], goal: {position: [-1.8541, 5.7063], tolerance: 0.2}}
  - {pose: [3.5267, -4.8541, 486.0000], goal: {position: [-3.5267, 4.8541], tolerance: 0.2}}
  - {pose: [4.8541, -3.5267, 504.0000], goal: {position: [-4.8541, 3.5267], tolerance: 0.2}}
  - {pose: [5.7063, -1.8541, 522.0000], goal: {position: [-5.7063, 1.8541], tolerance: 0.2}}
controller:
  type: self_organizing
  params: {v_max: 0.4}
