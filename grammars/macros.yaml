# Macros (thesis §4.2.2): complex instructions written as simpler English, compiled by the same
# grammar. `{name}` fills in an argument: `direction`/`side` (left or right), `other_side` (the
# opposite side), `setpoint` (the distance to hold: a number of inches or a quantity such as
# `the measurement value`), `unheld` (the macro's `measured_setpoint` text when the setpoint is a
# quantity, empty when it is a number). A macro has a `body` (statements), or a `condition` with an optional
# `prelude` (the measurements the condition needs, run before it is tested). A `navigate` body, if
# given, is the step used when the macro alone is repeated until the camera sees the ball (it finds
# its own way); a loop that tests a distance, or runs for a time, uses `body`. `cases` chooses a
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
    description: >
      the car is about to hit what is ahead (the front sensor reads under 10 inches), or behind
      (the back sensor) when said, or when the drive the condition ends goes backward
    argument: direction
    cases:
      forward:
        condition: the forward distance is less than 10 inches
      backward:
        condition: the back distance is less than 10 inches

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

  follow_maze:
    thesis: tables 6.7, 6.8 (while the camera can not see the orange ball, follow the maze)
    description: >
      one step of the left-hand rule, the pan head facing left (written for either hand: `follow the
      left/right wall` repeated until the camera sees the ball uses it with its own side). Seeing
      the ball on the left, stop (the camera keeps facing it). An opening on the left (over 44
      inches: in corridors of 36 to 60 inches the rover holds the left wall at under 32, and an
      opening reads at least its width): move up to its middle (12 inches on when the way is clear:
      the reading passes 44 inches only some 8 inches past the near edge, as the cone's trailing
      ray leaves the opening's side wall, so the turn comes about 20 inches in, short of the far
      corner of an opening down to 30 inches (with 16, a jittered 36-in maze 2 met it); else up to
      14 inches from the wall ahead: in a corner that is the middle of any corridor from 36 to 60
      inches; turning at the opening's near edge clips its corner), turn left, and go on
      until the new corridor's left wall is beside the rover (under 40 inches: the gap between the
      thresholds keeps a wall's edge from reading as an opening; with 34, a rover that came into a
      45-in corridor off its middle, 36 in from that wall, drove its whole length without holding
      it, into a dead end too near the far wall to turn around), then 6 inches on, the camera not
      seeing the ball (stopped where the wall is first heard, the sonar cone straddles the wall's end,
      and at rest it read an opening there: a slow rover, whose stop carries it on less, turned into
      the wall it had just found and circled; at speed 20 or 25, 14 of 30 runs in maze 1, maze 2 and
      generated mazes timed out). The way ahead clear (over 20
      inches): hold the left wall at the setpoint (a measured one over 26 inches, 20 inches: see
      below). Blocked ahead: stop and look ahead for the ball (passing a ball in the middle
      of a wide dead end, the rover sees it only there), then to the left again: at rest the sonar
      reads an opening that, sweeping past its edge in motion, read under 44 inches until the wall
      ahead was close (in a 34-in corridor, at the last cell; the rover turned around and circled
      for ever); take it as above, else look right and take an opening there (over 44 inches), else
      turn around. Every forward move is guarded by the front sensor.
    defaults: {setpoint: the measurement value, side: left}
    # A measured setpoint over 26 inches is not held: it holds 20 inches, the default, instead. Over
    # 44 the rover read an opening, not a wall (it looked up a corridor as it measured); over 26 it
    # measured in a corridor wider than others may be (a maze of several widths), and held in one
    # of 36 inches it brings the rover within 8 in of the far wall, where the front cone reads that
    # wall as blocking the way and a turn there has no room (a measured 29 in from a 58-in corridor:
    # table 6.7 stopped in a 36-in one). Filled in as {unheld} when the setpoint is a quantity; a
    # number is held as written.
    measured_setpoint: &unheld " or {setpoint} is greater than 26 inches and the {side} distance is greater than 20 inches"
    body: &hand_on_the_wall |
      pan the camera {side}
      get the {side} distance
      if the camera sees the orange ball:
          stop
      otherwise if the {side} distance is greater than 44 inches:
          if the forward distance is greater than 30 inches, move forward 12 inches.
          otherwise, move forward until the forward distance is less than 14 inches.
          turn the car {side}
          get the {side} distance
          while the {side} distance is greater than 40 inches and the forward distance is greater than 20 inches, get the {side} distance, move forward.
          if the forward distance is greater than 26 inches and the camera can not see the orange ball, move forward 6 inches.
          otherwise, stop.
      otherwise if the forward distance is greater than 20 inches:
          if the {side} distance is greater than {setpoint}{unheld}, veer {side}.
          otherwise, veer {other_side}.
      otherwise:
          stop
          pan the camera center
          if the camera can not see the orange ball:
              pan the camera {side}
              get the {side} distance
              if the camera sees the orange ball, stop.
              otherwise if the {side} distance is greater than 44 inches:
                  turn the car {side}
                  get the {side} distance
                  while the {side} distance is greater than 40 inches and the forward distance is greater than 20 inches, get the {side} distance, move forward.
                  if the forward distance is greater than 26 inches and the camera can not see the orange ball, move forward 6 inches.
                  otherwise, stop.
              otherwise:
                  pan the camera {other_side}
                  get the {other_side} distance
                  if the camera sees the orange ball, stop.
                  otherwise if the {other_side} distance is greater than 44 inches, turn the car {other_side}.
                  otherwise, turn the car around.
    standalone: until the camera sees the orange ball, follow the {side}-hand rule using {setpoint}

  follow_wall:
    thesis: tables 6.5, 6.6, 6.9 (follow the right wall [using the measurement value])
    description: >
      one step of wall following: face the pan head to that side, measure the wall, and go straight
      on at the setpoint (within half an inch, as `equal` reads), bend toward the wall when too far,
      away from it when too close — but only while the way ahead is clear (over 20 inches);
      otherwise stop. In a loop that tests a distance (the thesis's tables) or runs for a time, that
      is all it does: the loop decides where the following ends. Repeated until the camera sees the
      ball, the step finds its own way with that hand on the wall (`navigate`): the step of `follow
      the maze` above, with this side's hand (the left hand is the maze's own rule). On its own it
      repeats until the wall ahead is within 30 inches.
    defaults: {setpoint: the measurement value}
    measured_setpoint: *unheld  # for the `navigate` step, the maze's own
    body: |
      pan the camera {side}
      get the {side} distance
      if the forward distance is greater than 20 inches:
          if the {side} distance is equal to {setpoint}, move forward.
          otherwise if the {side} distance is greater than {setpoint}, veer {side}.
          otherwise, veer {other_side}.
      otherwise, stop.
    navigate: *hand_on_the_wall  # the maze rule with this hand (follow_maze, above)
    standalone: while the forward distance is greater than 30 inches, follow the {side} wall using {setpoint}
