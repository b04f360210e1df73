# expect: 4:38: robots.0.shortest_path: expected a number, not text in quotes
goal: {position: [5, 5]}
robots:
  - {pose: [0, 0, 0], shortest_path: "7"}
