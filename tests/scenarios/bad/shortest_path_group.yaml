# expect: 4:67: robots.0.shortest_path: shortest_path is for a single robot, not a group
goal: {position: [5, 5]}
robots:
  - {count: 3, region: {min: [0, 0], max: [3, 3]}, shortest_path: 4}
