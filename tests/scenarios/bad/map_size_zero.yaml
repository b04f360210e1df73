# expect: 5:11: world.map.size: both sides must be > 0
world:
  map:
    image: ../../../scenarios/maps/cave.png
    size: [10, 0]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
