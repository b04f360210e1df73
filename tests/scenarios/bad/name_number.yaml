# expect: 4:11: robots.0.name: expected a string
goal: {position: [5, 5]}
robots:
  - name: [1, 2]
    pose: [0, 0, 0]
