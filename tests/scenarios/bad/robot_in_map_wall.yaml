# expect: 9:11: robots.0.pose: robot 'robot1' at (2, 2) overlaps an obstacle or lies outside the bounds; the nearest free point is (
world:
  map:
    image: maps/black16.png
    size: [4, 4]
    origin: [0, 0]
goal: {position: [8, 8]}
robots:
  - pose: [2, 2, 0]
