world:
  bounds: {min: [-2, -2], max: [6, 6]}
  map: {image: corpus/png_map/grey8.png, size: [4, 4], origin: [0, 0]}
goal: {position: [5, 5]}
robots:
  - pose: [-1, -1, 45]
  - {count: 3, region: {min: [4.5, -1.5], max: [5.5, 3]}, yaw: random}
