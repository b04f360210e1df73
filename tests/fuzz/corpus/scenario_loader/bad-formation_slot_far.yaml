# expect: 9:11: formation.slots.0: rho_d must be > 0 and <= 1e+06 (metres)
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - pose: [-2, 0, 0]
controller: {type: leader_follower}
formation:
  shape: custom
  slots: [[1e308, 0]]
