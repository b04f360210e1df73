# Thesis 9.1.2.2: the follower starts facing away from the leader. No smooth
# law can turn it round on the spot (Brockett), so it backs up toward the
# leader while turning, then drives forward into the slot 1 m behind.
name: thesis/ch9-follower-180deg
description: "Leader-follower, follower behind the leader facing the other way (thesis 9.1.2.2: it backs up, stops, turns): straight leader, rho_d 1 m"
sim: {dt: 0.1, max_time: 60}
world:
  bounds: {min: [0, 0], max: [20, 8]}
robots:
  - name: leader
    pose: [3, 4, 0]
    goal: {position: [17, 4], tolerance: 0.2}
  - name: follower
    pose: [1.5, 3.3, 180]
controller:
  type: leader_follower
formation:
  shape: platoon
  spacing: 1.0
  leader_motion: {v: 0.4, omega_deg: 0}
  settle_time: 10
