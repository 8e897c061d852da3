name: open
description: An empty 20 ft x 20 ft room (thesis table 6.1). The rover starts in the middle, facing north.
walls:
  - [0, 0, 240, 0]
  - [240, 0, 240, 240]
  - [240, 240, 0, 240]
  - [0, 240, 0, 0]
start: {x: 120, y: 100, heading: 90}
