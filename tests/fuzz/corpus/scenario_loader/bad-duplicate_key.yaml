# expect: 5:1: goal: duplicate key 'goal'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
goal: {position: [6, 6]}
