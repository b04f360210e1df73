# Three X80s in a platoon behind a leader driving straight, about six
# seconds: a formation on real robots (or three emulated ones);
# docs/hardware.md. The hardware backend's end-to-end test runs it.
name: hardware/x80-platoon
description: three X80s in a platoon behind a straight-driving leader, for hardware
seed: 1
sim: {dt: 0.1, max_time: 20, stop: leader_arrived}
world:
  bounds: {min: [-4, -2], max: [4, 2]}
robots:
  - name: leader
    pose: [0, 0, 0]
    goal: {position: [1.8, 0], tolerance: 0.15}
  # In their slots from the start: on real odometry, whose tick is 0.67 mm,
  # a follower that crawls into its slot shows steps of a tick or two.
  - {name: follower1, pose: [-0.8, 0, 0]}
  - {name: follower2, pose: [-1.6, 0, 0]}
controller:
  type: leader_follower
formation:
  shape: platoon
  spacing: 0.8
  leader_motion: {v: 0.3, omega_deg: 0}
  settle_time: 2
