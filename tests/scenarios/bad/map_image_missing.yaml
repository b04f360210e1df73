# expect: 4:12: bad/maps/no-such-map.png': No such file or directory
world:
  map:
    image: maps/no-such-map.png
    size: [10, 10]
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
