# A V and a platoon of 3 and of 5 X80s through a wall with one gap of
# 1.0-3.0 m anywhere along it: the leader with the memory navigator, the
# followers with the leader's trail (follow_trail, the default) and without
# it, on the same worlds. A run succeeds when the team is in: the leader at
# the goal and every follower in its slot (sim.stop team_arrived, the
# families' default for a formation). docs/robustness.md gives the table.
name: navigation-formations
description: V and platoon of 3 and 5 through a wall gap, with and without the leader's trail
worlds:
  - {family: gap, params: {width: [1.0, 3.0]}, travellers: v, robots: 3}
  - {family: gap, params: {width: [1.0, 3.0]}, travellers: v, robots: 5}
  - {family: gap, params: {width: [1.0, 3.0]}, travellers: platoon, robots: 3}
  - {family: gap, params: {width: [1.0, 3.0]}, travellers: platoon, robots: 5}
seeds: {from: 1, count: 200}
controllers:
  - {name: trail}
  - {name: no-trail, set: {controller.follower.follow_trail: false}}
