# expect: 5:5: robots.0.colour: unknown key 'colour'
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
    colour: red
