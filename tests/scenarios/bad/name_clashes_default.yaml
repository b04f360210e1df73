# expect: 5:11: robots.1.name: two robots are named 'robot1'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
  - name: robot1
    pose: [2, 0, 0]
