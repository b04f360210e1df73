# expect: TODO
goal: {position: [5, 5]}
robots:
  - name: a
    pose: [0, 0, 0]
  - name: b
    pose: [0.3, 0, 0]
