# expect: 7:23: formation.slots.1: expected [rho_d m, alpha_d deg]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
formation:
  shape: custom
  slots: [[0.75, 30], [0.75]]
