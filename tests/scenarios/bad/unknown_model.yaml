# expect: 4:12: robots.0.model: 'pioneer' is not one of x80
goal: {position: [5, 5]}
robots:
  - model: pioneer
    pose: [0, 0, 0]
