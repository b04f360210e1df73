# expect: TODO
goal: {position: [5, 5]}
robots:
  - model: pioneer
    pose: [0, 0, 0]
