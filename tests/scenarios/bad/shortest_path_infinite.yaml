# expect: 4:38: robots.0.shortest_path: expected a finite number
goal: {position: [5, 5]}
robots:
  - {pose: [0, 0, 0], shortest_path: .inf}
