# expect: 3:9: robots: expected a non-empty list of robots
goal: {position: [5, 5]}
robots: []
