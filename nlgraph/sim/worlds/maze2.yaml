name: maze2
description: >
  Thesis maze 2 (section 6.7): a corridor east across the maze, then a left (north) to the ball.
  Two openings on the left lead into a loop around a block and back, so there are two routes: the
  left-hand rule takes the long way round the block, the direct route stays in the corridor. The
  goal is the ball's leg, north of the corridor.
walls:
  # main corridor, y 0..48, x 0..336
  - [0, 0, 336, 0]
  - [0, 0, 0, 48]
  - [0, 48, 96, 48]
  - [144, 48, 192, 48]
  - [240, 48, 288, 48]
  - [336, 0, 336, 200]
  # the loop: opening 1 (x 96..144), upper corridor (y 96..144), opening 2 (x 192..240)
  - [96, 48, 96, 144]
  - [96, 144, 240, 144]
  - [240, 144, 240, 48]
  - [144, 48, 144, 96]
  - [144, 96, 192, 96]
  - [192, 96, 192, 48]
  # the ball's leg, x 288..336, north to y 200
  - [288, 48, 288, 200]
  - [288, 200, 336, 200]
ball: {x: 312, y: 184, radius: 4, color: orange}
start: {x: 24, y: 24, heading: 0}
goal: {x_min: 288, y_min: 48, x_max: 336, y_max: 200}
