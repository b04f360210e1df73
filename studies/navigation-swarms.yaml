# Swarms of 5, 10 and 20 X80s (self_organizing, neighbours sensed) at a
# wall with one gap and at a C/U trap: members with the thesis' navigator
# (their default) and with the memory navigator, on the same worlds. A run
# succeeds when every member arrives at its own goal. docs/robustness.md
# gives the table: where swarms stand before their part of the work.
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
  - {name: thesis}
  - {name: memory, set: {controller.params.variant: memory}}
