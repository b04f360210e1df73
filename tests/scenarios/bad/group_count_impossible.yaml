# expect: 4:12: cannot place 1000000 robots in the region: at most 100 footprints
goal: {position: [5, 5]}
robots:
  - count: 1000000
    region: {min: [0, 0], max: [3, 3]}
