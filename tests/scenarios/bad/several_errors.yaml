# expect: TODO
sim:
  dt: -1
  stop: never
world:
  obstacles:
    - circle: {center: [3, 3], radius: 0}
goal: {position: [5, 5], tolerance: -1}
robots:
  - pose: [0, 0]
    wheels: 2
controller:
  params: {v_max: 0, k_q: 1}
