# expect: 5:11: robots.0.pose: a group is placed at random
goal: {position: [5, 5]}
robots:
  - count: 3
    pose: [0, 0, 0]
    region: {min: [0, 0], max: [3, 3]}
