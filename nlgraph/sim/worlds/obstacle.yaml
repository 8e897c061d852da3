name: obstacle
description: >
  A room with a box in the way (thesis table 6.3). The rover starts south of the box, facing it,
  and must go around its right (east) side; the goal is the area north of the box. Drawn for the
  thesis's car, whose turns are arcs (section 5.2): table 6.3's 40-unit thresholds assume a turn
  that carries the car forward, so `nlgraph run` turns so here (--turning-radius 0 pivots).
walls:
  - [0, 0, 240, 0]
  - [240, 0, 240, 240]
  - [240, 240, 0, 240]
  - [0, 240, 0, 0]
boxes:
  - {x: 90, y: 100, width: 60, height: 40}
start: {x: 120, y: 20, heading: 90}
goal: {x_min: 0, y_min: 140, x_max: 240, y_max: 240}
rover: {turning_radius: 10}  # the thesis's car (docs/sim.md)
