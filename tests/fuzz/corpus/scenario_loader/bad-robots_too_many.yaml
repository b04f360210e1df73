# expect: 6:12: robots.1.count: the list asks for 12000000 robots up to here; at most 10000000 are allowed in all
goal: {position: [5, 5]}
robots:
  - count: 6000000
    region: {min: [-1000000, -1000000], max: [1000000, 1000000]}
  - count: 6000000
    region: {min: [-1000000, -1000000], max: [1000000, 1000000]}
