world:
  map: {image: /dev/zero, size: [4, 4]}
goal: {position: [5, 5]}
robots:
  - pose: [-1, -1, 0]
