goal: {position: [5, 5]}
robots:  - pose: [0, 0, 0]
---
seed: 2
