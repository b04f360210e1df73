# expect: 4:3: world.obstacle: unknown key 'obstacle'
world:
  bounds: {min: [-1, -1], max: [6, 6]}
  obstacle:
    - circle: {center: [3, 3], radius: 0.5}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
