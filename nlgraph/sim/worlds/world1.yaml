name: world1
description: >
  Thesis world 1 (section 6.5): an open room with an orange ball. The rover starts facing away
  from the ball and must turn until its camera sees it.
walls:
  - [0, 0, 200, 0]
  - [200, 0, 200, 200]
  - [200, 200, 0, 200]
  - [0, 200, 0, 0]
ball: {x: 100, y: 160, radius: 4, color: orange}
start: {x: 100, y: 60, heading: 270}
