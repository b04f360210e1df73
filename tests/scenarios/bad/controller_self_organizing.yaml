# expect: 6:9: 'self_organizing' is not available in this version
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
controller:
  type: self_organizing
