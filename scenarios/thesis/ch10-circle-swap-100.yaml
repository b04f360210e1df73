# Beyond the thesis: the antipodal circle swap, a standard stress test of
# decentralized collision avoidance. 100 robots on a circle of radius 25 m,
# each facing the centre and bound for the opposite point (a per-robot goal),
# so all of them meet in the middle. Each is a self-organizing member that
# knows its neighbours only through its sensors, as in the thesis.
name: thesis/ch10-circle-swap-100
description: 100 robots on a circle swap to the antipodal points through the middle (beyond the thesis)
seed: 1
sim: {dt: 0.1, max_time: 1200, stop: all_arrived}
world:
  bounds: {min: [-27.0, -27.0], max: [27.0, 27.0]}
robots:
  - {pose: [25.0000, 0.0000, 180.0000], goal: {position: [-25.0000, -0.0000], tolerance: 0.2}}
  - {pose: [24.9507, 1.5698, 183.6000], goal: {position: [-24.9507, -1.5698], tolerance: 0.2}}
  - {pose: [24.8029, 3.1333, 187.2000], goal: {position: [-24.8029, -3.1333], tolerance: 0.2}}
  - {pose: [24.5572, 4.6845, 190.8000], goal: {position: [-24.5572, -4.6845], tolerance: 0.2}}
  - {pose: [24.2146, 6.2172, 194.4000], goal: {position: [-24.2146, -6.2172], tolerance: 0.2}}
  - {pose: [23.7764, 7.7254, 198.0000], goal: {position: [-23.7764, -7.7254], tolerance: 0.2}}
  - {pose: [23.2444, 9.2031, 201.6000], goal: {position: [-23.2444, -9.2031], tolerance: 0.2}}
  - {pose: [22.6207, 10.6445, 205.2000], goal: {position: [-22.6207, -10.6445], tolerance: 0.2}}
  - {pose: [21.9077, 12.0438, 208.8000], goal: {position: [-21.9077, -12.0438], tolerance: 0.2}}
  - {pose: [21.1082, 13.3957, 212.4000], goal: {position: [-21.1082, -13.3957], tolerance: 0.2}}
  - {pose: [20.2254, 14.6946, 216.0000], goal: {position: [-20.2254, -14.6946], tolerance: 0.2}}
  - {pose: [19.2628, 15.9356, 219.6000], goal: {position: [-19.2628, -15.9356], tolerance: 0.2}}
  - {pose: [18.2242, 17.1137, 223.2000], goal: {position: [-18.2242, -17.1137], tolerance: 0.2}}
  - {pose: [17.1137, 18.2242, 226.8000], goal: {position: [-17.1137, -18.2242], tolerance: 0.2}}
  - {pose: [15.9356, 19.2628, 230.4000], goal: {position: [-15.9356, -19.2628], tolerance: 0.2}}
  - {pose: [14.6946, 20.2254, 234.0000], goal: {position: [-14.6946, -20.2254], tolerance: 0.2}}
  - {pose: [13.3957, 21.1082, 237.6000], goal: {position: [-13.3957, -21.1082], tolerance: 0.2}}
  - {pose: [12.0438, 21.9077, 241.2000], goal: {position: [-12.0438, -21.9077], tolerance: 0.2}}
  - {pose: [10.6445, 22.6207, 244.8000], goal: {position: [-10.6445, -22.6207], tolerance: 0.2}}
  - {pose: [9.2031, 23.2444, 248.4000], goal: {position: [-9.2031, -23.2444], tolerance: 0.2}}
  - {pose: [7.7254, 23.7764, 252.0000], goal: {position: [-7.7254, -23.7764], tolerance: 0.2}}
  - {pose: [6.2172, 24.2146, 255.6000], goal: {position: [-6.2172, -24.2146], tolerance: 0.2}}
  - {pose: [4.6845, 24.5572, 259.2000], goal: {position: [-4.6845, -24.5572], tolerance: 0.2}}
  - {pose: [3.1333, 24.8029, 262.8000], goal: {position: [-3.1333, -24.8029], tolerance: 0.2}}
  - {pose: [1.5698, 24.9507, 266.4000], goal: {position: [-1.5698, -24.9507], tolerance: 0.2}}
  - {pose: [0.0000, 25.0000, 270.0000], goal: {position: [-0.0000, -25.0000], tolerance: 0.2}}
  - {pose: [-1.5698, 24.9507, 273.6000], goal: {position: [1.5698, -24.9507], tolerance: 0.2}}
  - {pose: [-3.1333, 24.8029, 277.2000], goal: {position: [3.1333, -24.8029], tolerance: 0.2}}
  - {pose: [-4.6845, 24.5572, 280.8000], goal: {position: [4.6845, -24.5572], tolerance: 0.2}}
  - {pose: [-6.2172, 24.2146, 284.4000], goal: {position: [6.2172, -24.2146], tolerance: 0.2}}
  - {pose: [-7.7254, 23.7764, 288.0000], goal: {position: [7.7254, -23.7764], tolerance: 0.2}}
  - {pose: [-9.2031, 23.2444, 291.6000], goal: {position: [9.2031, -23.2444], tolerance: 0.2}}
  - {pose: [-10.6445, 22.6207, 295.2000], goal: {position: [10.6445, -22.6207], tolerance: 0.2}}
  - {pose: [-12.0438, 21.9077, 298.8000], goal: {position: [12.0438, -21.9077], tolerance: 0.2}}
  - {pose: [-13.3957, 21.1082, 302.4000], goal: {position: [13.3957, -21.1082], tolerance: 0.2}}
  - {pose: [-14.6946, 20.2254, 306.0000], goal: {position: [14.6946, -20.2254], tolerance: 0.2}}
  - {pose: [-15.9356, 19.2628, 309.6000], goal: {position: [15.9356, -19.2628], tolerance: 0.2}}
  - {pose: [-17.1137, 18.2242, 313.2000], goal: {position: [17.1137, -18.2242], tolerance: 0.2}}
  - {pose: [-18.2242, 17.1137, 316.8000], goal: {position: [18.2242, -17.1137], tolerance: 0.2}}
  - {pose: [-19.2628, 15.9356, 320.4000], goal: {position: [19.2628, -15.9356], tolerance: 0.2}}
  - {pose: [-20.2254, 14.6946, 324.0000], goal: {position: [20.2254, -14.6946], tolerance: 0.2}}
  - {pose: [-21.1082, 13.3957, 327.6000], goal: {position: [21.1082, -13.3957], tolerance: 0.2}}
  - {pose: [-21.9077, 12.0438, 331.2000], goal: {position: [21.9077, -12.0438], tolerance: 0.2}}
  - {pose: [-22.6207, 10.6445, 334.8000], goal: {position: [22.6207, -10.6445], tolerance: 0.2}}
  - {pose: [-23.2444, 9.2031, 338.4000], goal: {position: [23.2444, -9.2031], tolerance: 0.2}}
  - {pose: [-23.7764, 7.7254, 342.0000], goal: {position: [23.7764, -7.7254], tolerance: 0.2}}
  - {pose: [-24.2146, 6.2172, 345.6000], goal: {position: [24.2146, -6.2172], tolerance: 0.2}}
  - {pose: [-24.5572, 4.6845, 349.2000], goal: {position: [24.5572, -4.6845], tolerance: 0.2}}
  - {pose: [-24.8029, 3.1333, 352.8000], goal: {position: [24.8029, -3.1333], tolerance: 0.2}}
  - {pose: [-24.9507, 1.5698, 356.4000], goal: {position: [24.9507, -1.5698], tolerance: 0.2}}
  - {pose: [-25.0000, 0.0000, 360.0000], goal: {position: [25.0000, -0.0000], tolerance: 0.2}}
  - {pose: [-24.9507, -1.5698, 363.6000], goal: {position: [24.9507, 1.5698], tolerance: 0.2}}
  - {pose: [-24.8029, -3.1333, 367.2000], goal: {position: [24.8029, 3.1333], tolerance: 0.2}}
  - {pose: [-24.5572, -4.6845, 370.8000], goal: {position: [24.5572, 4.6845], tolerance: 0.2}}
  - {pose: [-24.2146, -6.2172, 374.4000], goal: {position: [24.2146, 6.2172], tolerance: 0.2}}
  - {pose: [-23.7764, -7.7254, 378.0000], goal: {position: [23.7764, 7.7254], tolerance: 0.2}}
  - {pose: [-23.2444, -9.2031, 381.6000], goal: {position: [23.2444, 9.2031], tolerance: 0.2}}
  - {pose: [-22.6207, -10.6445, 385.2000], goal: {position: [22.6207, 10.6445], tolerance: 0.2}}
  - {pose: [-21.9077, -12.0438, 388.8000], goal: {position: [21.9077, 12.0438], tolerance: 0.2}}
  - {pose: [-21.1082, -13.3957, 392.4000], goal: {position: [21.1082, 13.3957], tolerance: 0.2}}
  - {pose: [-20.2254, -14.6946, 396.0000], goal: {position: [20.2254, 14.6946], tolerance: 0.2}}
  - {pose: [-19.2628, -15.9356, 399.6000], goal: {position: [19.2628, 15.9356], tolerance: 0.2}}
  - {pose: [-18.2242, -17.1137, 403.2000], goal: {position: [18.2242, 17.1137], tolerance: 0.2}}
  - {pose: [-17.1137, -18.2242, 406.8000], goal: {position: [17.1137, 18.2242], tolerance: 0.2}}
  - {pose: [-15.9356, -19.2628, 410.4000], goal: {position: [15.9356, 19.2628], tolerance: 0.2}}
  - {pose: [-14.6946, -20.2254, 414.0000], goal: {position: [14.6946, 20.2254], tolerance: 0.2}}
  - {pose: [-13.3957, -21.1082, 417.6000], goal: {position: [13.3957, 21.1082], tolerance: 0.2}}
  - {pose: [-12.0438, -21.9077, 421.2000], goal: {position: [12.0438, 21.9077], tolerance: 0.2}}
  - {pose: [-10.6445, -22.6207, 424.8000], goal: {position: [10.6445, 22.6207], tolerance: 0.2}}
  - {pose: [-9.2031, -23.2444, 428.4000], goal: {position: [9.2031, 23.2444], tolerance: 0.2}}
  - {pose: [-7.7254, -23.7764, 432.0000], goal: {position: [7.7254, 23.7764], tolerance: 0.2}}
  - {pose: [-6.2172, -24.2146, 435.6000], goal: {position: [6.2172, 24.2146], tolerance: 0.2}}
  - {pose: [-4.6845, -24.5572, 439.2000], goal: {position: [4.6845, 24.5572], tolerance: 0.2}}
  - {pose: [-3.1333, -24.8029, 442.8000], goal: {position: [3.1333, 24.8029], tolerance: 0.2}}
  - {pose: [-1.5698, -24.9507, 446.4000], goal: {position: [1.5698, 24.9507], tolerance: 0.2}}
  - {pose: [-0.0000, -25.0000, 450.0000], goal: {position: [0.0000, 25.0000], tolerance: 0.2}}
  - {pose: [1.5698, -24.9507, 453.6000], goal: {position: [-1.5698, 24.9507], tolerance: 0.2}}
  - {pose: [3.1333, -24.8029, 457.2000], goal: {position: [-3.1333, 24.8029], tolerance: 0.2}}
  - {pose: [4.6845, -24.5572, 460.8000], goal: {position: [-4.6845, 24.5572], tolerance: 0.2}}
  - {pose: [6.2172, -24.2146, 464.4000], goal: {position: [-6.2172, 24.2146], tolerance: 0.2}}
  - {pose: [7.7254, -23.7764, 468.0000], goal: {position: [-7.7254, 23.7764], tolerance: 0.2}}
  - {pose: [9.2031, -23.2444, 471.6000], goal: {position: [-9.2031, 23.2444], tolerance: 0.2}}
  - {pose: [10.6445, -22.6207, 475.2000], goal: {position: [-10.6445, 22.6207], tolerance: 0.2}}
  - {pose: [12.0438, -21.9077, 478.8000], goal: {position: [-12.0438, 21.9077], tolerance: 0.2}}
  - {pose: [13.3957, -21.1082, 482.4000], goal: {position: [-13.3957, 21.1082], tolerance: 0.2}}
  - {pose: [14.6946, -20.2254, 486.0000], goal: {position: [-14.6946, 20.2254], tolerance: 0.2}}
  - {pose: [15.9356, -19.2628, 489.6000], goal: {position: [-15.9356, 19.2628], tolerance: 0.2}}
  - {pose: [17.1137, -18.2242, 493.2000], goal: {position: [-17.1137, 18.2242], tolerance: 0.2}}
  - {pose: [18.2242, -17.1137, 496.8000], goal: {position: [-18.2242, 17.1137], tolerance: 0.2}}
  - {pose: [19.2628, -15.9356, 500.4000], goal: {position: [-19.2628, 15.9356], tolerance: 0.2}}
  - {pose: [20.2254, -14.6946, 504.0000], goal: {position: [-20.2254, 14.6946], tolerance: 0.2}}
  - {pose: [21.1082, -13.3957, 507.6000], goal: {position: [-21.1082, 13.3957], tolerance: 0.2}}
  - {pose: [21.9077, -12.0438, 511.2000], goal: {position: [-21.9077, 12.0438], tolerance: 0.2}}
  - {pose: [22.6207, -10.6445, 514.8000], goal: {position: [-22.6207, 10.6445], tolerance: 0.2}}
  - {pose: [23.2444, -9.2031, 518.4000], goal: {position: [-23.2444, 9.2031], tolerance: 0.2}}
  - {pose: [23.7764, -7.7254, 522.0000], goal: {position: [-23.7764, 7.7254], tolerance: 0.2}}
  - {pose: [24.2146, -6.2172, 525.6000], goal: {position: [-24.2146, 6.2172], tolerance: 0.2}}
  - {pose: [24.5572, -4.6845, 529.2000], goal: {position: [-24.5572, 4.6845], tolerance: 0.2}}
  - {pose: [24.8029, -3.1333, 532.8000], goal: {position: [-24.8029, 3.1333], tolerance: 0.2}}
  - {pose: [24.9507, -1.5698, 536.4000], goal: {position: [-24.9507, 1.5698], tolerance: 0.2}}
controller:
  type: self_organizing
  params: {v_max: 0.4}
