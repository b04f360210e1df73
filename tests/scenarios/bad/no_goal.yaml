# expect: TODO
controller: {type: velocity_potential}
robots:
  - name: lost
    pose: [0, 0, 0]
