# expect: 5:5: robots.1: a robot needs a pose
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - name: second
    model: x80
