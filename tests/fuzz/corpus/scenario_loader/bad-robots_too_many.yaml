# expect: 6:12: robots.1.count: the list asks for 1200000 robots up to here; at most 1000000 are allowed in all
goal: {position: [5, 5]}
robots:
  - count: 600000
    region: {min: [-1000000, -1000000], max: [1000000, 1000000]}
  - count: 600000
    region: {min: [-1000000, -1000000], max: [1000000, 1000000]}
