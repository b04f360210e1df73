# expect: 2:1: a scenario is a mapping of keys
- goal: {position: [5, 5]}
- robots: []
