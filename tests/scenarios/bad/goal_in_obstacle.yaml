# expect: 5:18: goal.position: no robot can arrive at (5, 0): a footprint of radius 0.19 m centred within 0.1 m of it would overlap an obstacle or a wall, or leave the bounds; the nearest free point is (
world:
  obstacles:
    - circle: {center: [5, 0], radius: 1}
goal: {position: [5, 0]}
robots:
  - pose: [0, 0, 0]
