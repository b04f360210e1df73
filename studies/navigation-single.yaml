# One X80 through every world family: the memory navigator (the default),
# the thesis' navigator and the APF baseline on the same worlds (one
# instance per seed, the same for each controller). docs/robustness.md
# gives the tables; more seeds: --set is not needed, edit `count`.
name: navigation-single
description: one X80 per world family, memory vs thesis vs APF
worlds:
  - family: trap
  - family: gap
  - family: rooms
  - family: maze
  - family: clutter
  - family: cave
seeds: {from: 1, count: 200}
controllers:
  - {name: memory}
  - {name: thesis, set: {controller.params.variant: thesis}}
  - {name: apf, set: {controller.type: apf}}
