# Thesis 9.1.4.2 at the X80s' real scale (0.75 m, 30 deg, 0.6 m/s): the
# followers hold a V behind a leader driving straight.
name: thesis/ch9-x80-v
description: "three X80s in a V behind a straight leader at 0.6 m/s, 0.75 m, 30 deg (thesis 9.1.4.2)"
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
  shape: v
  spacing: 0.75
  angle_deg: 30
  leader_motion: {v: 0.6, omega_deg: 0}
  settle_time: 8
