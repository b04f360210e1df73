# expect: TODO
goal: {position: [5, 5]}
robots:
  - count: 3
