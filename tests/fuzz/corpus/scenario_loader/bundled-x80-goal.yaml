# One X80 to a goal 1.5 m ahead, past a post: a first run on a real robot
# (or the emulator), about ten seconds; docs/hardware.md. The hardware
# backend's end-to-end test drives it through the emulator.
name: hardware/x80-goal
description: one X80 to a goal 1.5 m ahead past a post, for a first run on hardware
seed: 1
sim: {dt: 0.1, max_time: 30}
world:
  bounds: {min: [-2, -2], max: [4, 2]}
  obstacles:
    - circle: {center: [0.8, 0.55], radius: 0.15}
robots:
  - name: solo
    pose: [0, 0, 0]
    goal: {position: [1.5, 0], tolerance: 0.15}
controller:
  type: velocity_potential
