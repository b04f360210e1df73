# expect: 4:38: robots.0.shortest_path: -1 must be >= 0 and <= 1e+09 (metres)
goal: {position: [5, 5]}
robots:
  - {pose: [0, 0, 0], shortest_path: -1}
