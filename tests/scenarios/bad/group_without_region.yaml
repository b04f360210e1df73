# expect: 4:5: robots.0: a group (count) needs a region
goal: {position: [5, 5]}
robots:
  - count: 3
