# expect: 6:11: robots.1.name: two robots are named 'scout'
goal: {position: [5, 5]}
robots:
  - name: scout
    pose: [0, 0, 0]
  - name: scout
    pose: [2, 0, 0]
