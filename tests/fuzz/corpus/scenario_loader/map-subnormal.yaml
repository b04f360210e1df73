world:
  map: {image: corpus/png_map/palette.png, size: [5e-324, 5e-324]}
goal: {position: [5, 5]}
robots:
  - pose: [-1, -1, 0]
