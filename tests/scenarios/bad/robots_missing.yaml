# expect: TODO
goal: {position: [5, 5]}
sim: {dt: 0.1}
