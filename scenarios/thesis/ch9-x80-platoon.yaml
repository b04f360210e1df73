# Thesis 9.1.4.1 at the X80s' real scale: three robots start in a V; the
# leader drives straight at 0.6 m/s and the two followers line up 0.75 m apart
# behind it.
name: thesis/ch9-x80-platoon
description: "three X80s from a V into a platoon behind a straight leader at 0.6 m/s, 0.75 m (thesis 9.1.4.1)"
seed: 1
sim: {dt: 0.1, max_time: 60}
world:
  bounds: {min: [-2, -3], max: [14, 3]}
robots:
  - name: leader
    pose: [1.5, 0, 0]
  - name: follower1
    pose: [0.85, 0.37, 0]
  - name: follower2
    pose: [0.85, -0.37, 0]
goal: {position: [11, 0], tolerance: 0.2}
controller:
  type: leader_follower
  follower: {v_max: 1.0}
formation:
  shape: platoon
  spacing: 0.75
  angle_deg: 30
  leader_motion: {v: 0.6, omega_deg: 0}
  settle_time: 8
