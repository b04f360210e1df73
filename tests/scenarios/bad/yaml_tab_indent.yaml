# expect: 4:2: illegal block entry
goal: {position: [5, 5]}
robots:
	- pose: [0, 0, 0]
