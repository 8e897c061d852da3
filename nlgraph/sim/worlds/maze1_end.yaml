name: maze1_end
description: >
  Thesis maze 1 with nothing placed for the camera: the last leg has no pocket and the orange
  ball stands at its far (north) end. Otherwise as maze1: 48 in corridors, north to a corner, west,
  north into the last leg. The goal is the last leg beyond its junction with the second leg.
walls:
  # leg A (north-going), x 0..48
  - [0, 0, 48, 0]
  - [48, 0, 48, 160]
  - [0, 0, 0, 112]
  # leg B (west-going), y 112..160
  - [48, 160, -160, 160]
  - [0, 112, -208, 112]
  # leg C (north-going), x -208..-160, closed at y 320
  - [-208, 112, -208, 320]
  - [-160, 160, -160, 320]
  - [-208, 320, -160, 320]
ball: {x: -184, y: 304, radius: 4, color: orange}
start: {x: 24, y: 20, heading: 90}
goal: {x_min: -208, y_min: 160, x_max: -160, y_max: 320}
