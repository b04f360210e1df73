# expect: 7:11: robots.1.pose: robot 'b' overlaps robot 'a'
goal: {position: [5, 5]}
robots:
  - name: a
    pose: [0, 0, 0]
  - name: b
    pose: [0.3, 0, 0]
