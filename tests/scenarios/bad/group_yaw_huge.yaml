# expect: 4:57: robots.0.yaw: -20000 must be within +-10000 degrees
goal: {position: [5, 5]}
robots:
  - {count: 3, region: {min: [0, 0], max: [3, 3]}, yaw: -20000}
