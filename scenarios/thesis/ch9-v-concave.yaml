# Thesis 9.2.2.3: the leader drives into a C-shaped obstacle and escapes with
# the velocity potential; the followers fall into single file while the C is
# in view, back up to make room, and form the V again behind it. The C is
# 2.6 m wide and 2.0 m deep inside (ch8's is 1.8 m, room for one X80 to
# turn): the team must turn round in it. Followers chain from their
# predecessor, so the file goes where the robot ahead went.
name: thesis/ch9-v-concave
description: "5-robot V at a concave (C-shaped) obstacle (thesis 9.2.2.3)"
seed: 1
sim: {dt: 0.1, max_time: 300}
world:
  bounds: {min: [-2, -5], max: [13, 5]}
  obstacles:
    - polygon: [[5.0, 1.5], [7.2, 1.5], [7.2, -1.5], [5.0, -1.5], [5.0, -1.3], [7.0, -1.3],
                [7.0, 1.3], [5.0, 1.3]]
robots:
  - name: leader
    pose: [3.0, 0, 0]
  - name: follower1
    pose: [2.35, 0.37, 0]
  - name: follower2
    pose: [2.35, -0.37, 0]
  - name: follower3
    pose: [1.70, 0.75, 0]
  - name: follower4
    pose: [1.70, -0.75, 0]
goal: {position: [10, 0], tolerance: 0.2}
controller:
  type: leader_follower
  params: {v_max: 0.4, omega_max: 0.5, k_a: 0.8, k_n: 1.0, k_t: 1.0, k_o: 1.0,
           goal_radius: 1.0, obstacle_radius: 1.0}
formation:
  shape: v
  spacing: 0.75
  reference: predecessor
  angle_deg: 30
