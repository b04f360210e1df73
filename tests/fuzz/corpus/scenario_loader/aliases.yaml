goal: &g {position: [5, 0], tolerance: 0.2}
world:
  obstacles:
    - &p {polygon: [[1, -1], [2, -1], [2, 1], [1.5, 0.2], [1, 1]]}
    - *p
    - {circle: {center: [3, 2], radius: 0.3}}
robots:
  - &r {pose: [0, 0, 0], goal: *g}
  - {pose: [0, 1, 0], goal: *g}
a0: &a0 [x, x, x, x, x, x, x, x, x, x]
a1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
a2: [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
