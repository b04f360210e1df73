# expect: 2:13: sim.stop: 'when_done' is not one of all_arrived | first_arrived | leader_arrived | max_time
sim: {stop: when_done}
goal: {position: [5, 5]}
robots:
  - pose: [0, 0, 0]
