name: maze1
description: >
  Thesis maze 1 (section 6.6): forward (north) to a corner, left (west), forward to the next
  corner, right (north) into the last leg. The orange ball sits in a pocket on the west side of
  the last leg. Corridors are 48 inches wide. The goal is the last leg (the ball's leg)
  beyond its junction with the second leg, pocket included.
walls:
  # leg A (north-going), x 0..48
  - [0, 0, 48, 0]
  - [48, 0, 48, 160]
  - [0, 0, 0, 112]
  # leg B (west-going), y 112..160
  - [48, 160, -160, 160]
  - [0, 112, -208, 112]
  # leg C (north-going), x -208..-160, with a pocket on its west side at y 240..288
  - [-208, 112, -208, 240]
  - [-208, 288, -208, 320]
  - [-160, 160, -160, 320]
  - [-208, 320, -160, 320]
  - [-208, 240, -256, 240]
  - [-256, 240, -256, 288]
  - [-256, 288, -208, 288]
ball: {x: -236, y: 264, radius: 4, color: orange}
start: {x: 24, y: 20, heading: 90}
goal: {x_min: -256, y_min: 160, x_max: -160, y_max: 320}
