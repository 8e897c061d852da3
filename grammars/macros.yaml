# Macros (thesis §4.2.2): complex instructions written as simpler English, compiled by the same
# grammar. `{name}` fills in an argument: `direction`/`side` (left or right), `other_side` (the
# opposite side), `setpoint` (the distance to hold: a number of inches or a quantity such as
# `the measurement value`). A macro has a `body` (statements), or a `condition` with an optional
# `prelude` (the measurements the condition needs, run before it is tested). `cases` chooses a
# definition by the value of an argument. Edit this file to change what the macros do; no Python
# needs to change.

macros:
  avoid:
    thesis: table 4.1 (the car should avoid the wall)
    description: look left and right, then turn toward the side with more room
    body: |
      pan the camera left
      get the left distance
      pan the camera right
      get the right distance
      pan the camera center
      if the left distance is greater than the right distance, turn the car left
      otherwise, turn the car right

  can_turn:
    thesis: table 4.2 (if the car can turn left); 30 inches is the car's turning room
    description: measure the distance on one side; there is room to turn when it exceeds 30 inches
    argument: direction
    cases:
      left:
        prelude: |
          pan the camera left
          get the left distance
          pan the camera center
        condition: the left distance is greater than 30 inches
      right:
        prelude: |
          pan the camera right
          get the right distance
          pan the camera center
        condition: the right distance is greater than 30 inches

  hit:
    description: the car is about to hit what is ahead (the front sensor reads under 10 inches)
    condition: the forward distance is less than 10 inches

  exists:
    description: something stands within 30 inches in that direction
    argument: direction
    cases:
      forward:
        condition: the forward distance is less than 30 inches
      backward:
        condition: the back distance is less than 30 inches
      left:
        prelude: |
          pan the camera left
          get the left distance
          pan the camera center
        condition: the left distance is less than 30 inches
      right:
        prelude: |
          pan the camera right
          get the right distance
          pan the camera center
        condition: the right distance is less than 30 inches

  follow_wall:
    thesis: tables 6.5, 6.6, 6.9 (follow the right wall [using the measurement value])
    description: >
      one step of wall following: measure the wall on that side and bend toward it when too far,
      away from it when too close (the pan head must face that side). Used inside a loop it holds
      the distance; on its own it repeats until the wall ahead is within 30 inches.
    defaults: {setpoint: 20 inches}
    body: |
      get the {side} distance
      if the {side} distance is greater than {setpoint}, veer {side}
      otherwise, veer {other_side}
    standalone: while the forward distance is greater than 30 inches, follow the {side} wall using {setpoint}

  follow_maze:
    thesis: tables 6.7, 6.8 (while the camera can not see the orange ball, follow the maze)
    description: >
      one step of the left-hand rule with the pan head facing left: take an opening on the left,
      else follow the left wall while the way ahead is clear, else look right and turn right,
      or turn around at a dead end.
    defaults: {setpoint: 20 inches}
    body: |
      get the left distance.
      if the left distance is greater than 50 inches, move forward 10 inches, turn the car left, move forward 24 inches.
      otherwise if the forward distance is greater than 30 inches, follow the left wall using {setpoint}.
      otherwise, stop, pan the camera right, get the right distance, pan the camera left.
      also if the right distance is greater than 30 inches, turn the car right.
      otherwise, turn the car around.
    standalone: until the camera sees the orange ball, follow the maze using {setpoint}
