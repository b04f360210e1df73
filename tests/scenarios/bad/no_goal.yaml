# expect: 4:5: robot 'lost' has no goal
controller: {type: velocity_potential}
robots:
  - name: lost
    pose: [0, 0, 0]
