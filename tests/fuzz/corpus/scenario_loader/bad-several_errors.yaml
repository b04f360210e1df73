# expect: 10:7: sim.dt: -1 must be > 0
# expect: 11:9: sim.stop: 'never' is not one of
# expect: 14:40: world.obstacles.0.circle.radius: 0 must be > 0
# expect: 15:37: goal.tolerance: -1 must be > 0
# expect: 20:19: controller.params.v_max: 0 must be > 0
# expect: 20:22: controller.params.k_q: unknown parameter
# expect: 18:5: robots.0.wheels: unknown key 'wheels'
# expect: 17:11: robots.0.pose: expected a pose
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
