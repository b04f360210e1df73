# expect: 2:26: goal.tol: unknown key 'tol'
goal: {position: [5, 5], tol: 0.2}
robots:
  - pose: [0, 0, 0]
