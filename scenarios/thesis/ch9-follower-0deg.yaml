# Thesis 9.1.2.1: a follower a little behind and beside a leader that drives
# straight, both heading the same way; it closes to rho_d = 1 m directly
# behind (alpha_d = 0).
name: thesis/ch9-follower-0deg
description: "Leader-follower, follower behind the leader at 0 deg (thesis 9.1.2.1): straight leader, rho_d 1 m"
sim: {dt: 0.1, max_time: 60}
world:
  bounds: {min: [0, 0], max: [20, 8]}
robots:
  - name: leader
    pose: [3, 4, 0]
    goal: {position: [17, 4], tolerance: 0.2}
  - name: follower
    pose: [0.8, 3.2, 0]
controller:
  type: leader_follower
formation:
  shape: platoon
  spacing: 1.0
  leader_motion: {v: 0.4, omega_deg: 0}
  settle_time: 10
