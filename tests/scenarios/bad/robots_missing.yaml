# expect: 0:0: the scenario needs a robots list
goal: {position: [5, 5]}
sim: {dt: 0.1}
