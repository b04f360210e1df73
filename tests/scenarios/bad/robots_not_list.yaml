# expect: 4:3: robots: expected a non-empty list of robots
goal: {position: [5, 5]}
robots:
  pose: [0, 0, 0]
