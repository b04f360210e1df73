# expect: TODO
goal: {position: [5, 5]}
robots:
  - name: scout
    pose: [0, 0, 0]
  - name: scout
    pose: [2, 0, 0]
