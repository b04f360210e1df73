sim: {dt: .nan, max_time: .inf}
goal: {position: [-.inf, 5], tolerance: .NaN}
robots:
  - pose: [0, 0, .inf]
  - {count: 0x10, region: {min: [0, 0], max: [3, 3]}, yaw: !!str 7}
seed: -0
