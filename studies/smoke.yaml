# The small sweep `make run` runs: a few worlds of two families, the memory
# navigator against the thesis' (studies/navigation-single.yaml is the
# full study).
name: smoke
description: traps and gaps, memory vs thesis, a few seeds
worlds:
  - family: trap
  - family: gap
seeds: {from: 1, count: 6}
controllers:
  - {name: memory}
  - {name: thesis, set: {controller.params.variant: thesis}}
