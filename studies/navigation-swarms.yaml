# Swarms of 5, 10 and 20 X80s (self_organizing, neighbours sensed) at a
# wall with one gap and at a C/U trap: members with the memory navigator
# (a family swarm's default) and with the thesis' navigator, on the same
# worlds. A run succeeds when every member arrives at its own goal.
# docs/robustness.md gives the table.
name: navigation-swarms
description: swarms of 5, 10 and 20 at a wall gap and at a trap, thesis vs memory members
worlds:
  - {family: gap, travellers: swarm, robots: 5}
  - {family: gap, travellers: swarm, robots: 10}
  - {family: gap, travellers: swarm, robots: 20}
  - {family: trap, travellers: swarm, robots: 5}
  - {family: trap, travellers: swarm, robots: 10}
  - {family: trap, travellers: swarm, robots: 20}
seeds: {from: 1, count: 100}
controllers:
  - {name: thesis, set: {controller.params.variant: thesis}}
  - {name: memory}
