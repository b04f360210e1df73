# expect: 5:11: world.map.size: a 16 x 16 px image over 5e-324 m x 5e-324 m has cells of 0 m x 0 m; they must be at least 1e-06 m
world:
  map:
    image: maps/white16.png
    size: [5e-324, 5e-324]
goal: {position: [5, 5]}
robots:
  - pose: [-1, -1, 0]
