# The key terms of nlgraph: Appendix A (table A.1) of the thesis, plus the vocabulary its missions use.
#
# Each entry maps one or more phrases (`values`) to key-term tokens of the grammar
# (grammars/mission.lark). `token` is the terminal; `value` is what the token means (a direction, a
# variable name, ...; defaults to the phrase); `tokens` lets one phrase stand for several tokens
# ("cannot" = CAN NOT). `inflect: verb` adds -s/-es/-ing/-ed forms, `inflect: noun` adds plurals.
# `category` and `name` are the thesis's own labels and only document the entry.
#
# To add synonyms without touching code, write a file in this same format and pass it with
# `nlgraph check --lexicon my_words.yaml` (or set NLGRAPH_LEXICON=path1:path2).

terms:
  # ---- Subjects
  - {category: Subject, name: Car Subject, token: CAR, values: [rover, car, vehicle, robot], inflect: noun}
  - {category: Subject, name: Camera Subject, token: CAMERA, values: [camera, pan head], inflect: noun}
  - {category: Subject, name: Obstacle Subject, token: OBSTACLE, values: [wall, obstacle, barrier, object], inflect: noun}
  - {category: Subject, name: Ball, token: BALL, values: [orange ball, ball, target], inflect: noun}
  - {category: Subject, name: Maze, token: MAZE, values: [maze, labyrinth], inflect: noun}

  # ---- Directions
  - {category: Directions, name: Forward Directions, token: FORWARD, value: forward, values: [onward, onwards, ahead, forward, forwards, fwd, straight, straight ahead, front, in front, in front of, in front of it, in front of the car, in front of the rover]}
  - {category: Directions, name: Backward Directions, token: BACKWARD, value: backward, values: [backward, backwards, back, in reverse, rearward, behind, behind it, behind the car, behind the rover]}
  - {category: Directions, name: Reverse Directions, token: AROUND, value: around, values: [around, about]}
  - {category: Directions, name: Left Directions, token: LEFT, value: left, values: [left, leftward, leftwards, left side, left-hand, left hand, on the left, on the left side, to its left, on your left, on its left, to your left, on the left-hand side, on the left hand side, counterclockwise, counter-clockwise, anticlockwise, anti-clockwise]}
  - {category: Directions, name: Right Directions, token: RIGHT, value: right, values: [right, rightward, rightwards, right side, right-hand, right hand, on the right, on the right side, to its right, on your right, on its right, to your right, on the right-hand side, on the right hand side, clockwise]}
  - {category: Directions, name: Pan Directions, token: UP, value: up, values: [up, upward, upwards]}
  - {category: Directions, name: Pan Directions, token: DOWN, value: down, values: [down, downward, downwards]}
  - {category: Directions, name: Pan Directions, token: CENTER, value: center, values: [center, centre, middle, back to the center, back to center, back to the centre, back to the middle]}

  # ---- Actions
  - {category: Actions, name: Turning Actions, token: TURN, values: [turn, pivot, transition, rotate, spin, swing], inflect: verb}
  - {category: Actions, name: Pan Action, token: PAN, values: [pan, point, aim, look, tilt, face the camera], inflect: verb}
  # the only sensor that turns is the pan head's (thesis §3.4: the pan and tilt assembly "rotate[s] the sensor
  # left, right and forward"), so a sensor being pointed can only be that one; named alone it stays `Which sensor`
  - {category: Actions, name: Pan the sensor, tokens: [PAN, CAMERA], values: [pan the sensor, pan the ultrasonic sensor, pan the ultrasonic, pan the sonar, pan the distance sensor, pan the range sensor, pan the pan sensor, pan the panning sensor, pan the pan head sensor, pan the sensor on the pan head, point the sensor, point the ultrasonic sensor, point the ultrasonic, point the sonar, point the distance sensor, point the range sensor, point the pan sensor, point the panning sensor, point the pan head sensor, point the sensor on the pan head, aim the sensor, aim the ultrasonic sensor, aim the ultrasonic, aim the sonar, aim the distance sensor, aim the range sensor, aim the pan sensor, aim the panning sensor, aim the pan head sensor, aim the sensor on the pan head, turn the sensor, turn the ultrasonic sensor, turn the ultrasonic, turn the sonar, turn the distance sensor, turn the range sensor, turn the pan sensor, turn the panning sensor, turn the pan head sensor, turn the sensor on the pan head, rotate the sensor, rotate the ultrasonic sensor, rotate the ultrasonic, rotate the sonar, rotate the distance sensor, rotate the range sensor, rotate the pan sensor, rotate the panning sensor, rotate the pan head sensor, rotate the sensor on the pan head, swing the sensor, swing the ultrasonic sensor, swing the ultrasonic, swing the sonar, swing the distance sensor, swing the range sensor, swing the pan sensor, swing the panning sensor, swing the pan head sensor, swing the sensor on the pan head], inflect: verb}
  - {category: Actions, name: Movement Actions, token: MOVE, values: [move, go, drive, proceed, accelerate, head, travel, roll, advance, went], inflect: verb}
  - {category: Actions, name: Stopping Actions, token: STOP, values: [stop, halt, brake, come to a stop, come to a halt, stop moving, stop driving, stop going, stop turning, stop rotating, stop moving forward, stop going forward, stop driving forward, stop moving backward, stop going backward], inflect: verb}
  - {category: Actions, name: Veer Action, token: VEER, values: [veer, steer, bear, drift, curve, arc], inflect: verb}
  - {category: Actions, name: Wait Action, token: WAIT, values: [wait], inflect: verb}
  # a pause stops the rover for its time (`pause for 2 seconds` is `stop for 2 seconds`); a wait only lets time pass
  - {category: Actions, name: Pause Action, token: STOP, values: [pause, sit, stay, stay still, hold still, stand still, keep still, remain still, stay put, stay stopped, remain stopped, sit still], inflect: verb}
  - {category: Actions, name: Get Action, token: GET, values: [get, measure, read, obtain, record, sense, take, check, remember, note, take a reading of, take a measurement of, make a measurement of], inflect: verb}
  - {category: Actions, name: Set Action, token: SET, values: [set, change, assign, store, make, save, put], inflect: verb}
  # "use it as the measurement value" (only `use`: "using" is how a follow takes its setpoint)
  - {category: Actions, name: Set Action (use as), token: SET, values: [use, uses]}
  - {category: Actions, name: Follow Action, token: FOLLOW, values: [follow, track, hug, trace, solve, navigate], inflect: verb}
  # the maze's rule by its name, and going through the maze (the maze step, left hand: thesis tables 6.7, 6.8)
  - {category: Actions, name: Left-hand rule, tokens: [FOLLOW, MAZE], values: [follow the left-hand rule, follow the left hand rule, use the left-hand rule, use the left hand rule, explore the maze, go through the maze, get through the maze, make your way through the maze, find your way through the maze, work your way through the maze], inflect: verb}
  # the maze's rule with the other hand: the maze step of the macro `follow_maze`, its side the right
  - {category: Actions, name: Right-hand rule, tokens: [FOLLOW, MAZE, RIGHT], values: [follow the right-hand rule, follow the right hand rule, use the right-hand rule, use the right hand rule], inflect: verb}
  # the rule as how the maze is followed ("navigate the maze with the left-hand rule"), not inflected
  - {category: Actions, name: By the left-hand rule, tokens: [FOLLOW, MAZE], values: [with the left-hand rule, with the left hand rule, by the left-hand rule, by the left hand rule, by following the left-hand rule, by following the left hand rule, according to the left-hand rule, according to the left hand rule]}
  - {category: Actions, name: By the right-hand rule, tokens: [FOLLOW, MAZE, RIGHT], values: [with the right-hand rule, with the right hand rule, by the right-hand rule, by the right hand rule, by following the right-hand rule, by following the right hand rule, according to the right-hand rule, according to the right hand rule]}
  - {category: Actions, name: Left hand on the wall, tokens: [FOLLOW, LEFT, OBSTACLE], values: [keep your left hand on the wall, keep the wall on your left, keep the wall on the left, keep the wall to your left, keep the wall to the left, keep the wall at your left, drive along the left wall, go along the left wall, move along the left wall, follow along the left wall, run along the left wall]}
  - {category: Actions, name: Wall kept on the right, tokens: [FOLLOW, RIGHT, OBSTACLE], values: [keep your right hand on the wall, keep the wall on your right, keep the wall on the right, keep the wall to your right, keep the wall to the right, keep the wall at your right, drive along the right wall, go along the right wall, move along the right wall, follow along the right wall, run along the right wall]}

  # ---- Units
  # `scale` converts to the internal unit (seconds, inches, degrees); what the user wrote stays in `source`
  - {category: Units, name: Time Units, token: SECONDS, value: s, values: [second, seconds, sec, secs, s]}
  - {category: Units, name: Time Units, token: SECONDS, value: s, scale: 0.001, values: [millisecond, milliseconds, ms]}
  - {category: Units, name: Time Units, token: SECONDS, value: s, scale: 60, values: [minute, minutes, min, mins]}
  - {category: Units, name: Time Units, token: SECONDS, value: s, scale: 3600, values: [hour, hours, hr, hrs]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, values: [inches, units, inch, unit, ″]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, scale: 12, values: [feet, foot, ft]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, scale: 36, values: [yard, yards, yd]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, scale: 0.393700787, values: [centimeter, centimeters, centimetre, centimetres, cm]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, scale: 0.0393700787, values: [millimeter, millimeters, millimetre, millimetres, mm]}
  - {category: Units, name: Distance Units, token: INCHES, value: in, scale: 39.3700787, values: [meter, meters, metre, metres, m]}
  - {category: Units, name: Rotation Units, token: DEGREES, value: deg, values: [degrees, degree, deg, °, º]}
  - {category: Units, name: Speed Units, token: PERCENT, value: percent, values: [percent, "%", per cent]}

  # ---- Magnitudes (comparisons)
  - {category: Magnitudes, name: Larger Magnitudes, token: GREATER, value: greater, values: [greater, more, above, larger, bigger, higher, farther, further, over, longer]}
  - {category: Magnitudes, name: Smaller Magnitudes, token: LESS, value: less, values: [less, fewer, below, smaller, lower, closer, nearer, under, shorter]}
  - {category: Magnitudes, name: Equivalent Magnitudes, token: EQUAL, value: equal, values: [same, equal, equals, exactly, the same as]}
  - {category: Magnitudes, name: At Least, token: ATLEAST, value: greater_equal, values: [at least, at or above, at or over, no less than, not less than, greater than or equal to, greater than or equal, more than or equal to, greater or equal to, equal to or greater than, equal to or more than, greater than or equals]}
  - {category: Magnitudes, name: At Most, token: ATMOST, value: less_equal, values: [at most, at or below, at or under, no more than, not more than, within, less than or equal to, less than or equal, equal to or less than, less or equal to, smaller than or equal to, less than or equals]}
  - {category: Magnitudes, name: Than, token: THAN, values: [than, as]}
  # "between 10 and 20 inches": at least the one and at most the other (nlgraph/grammar/amounts.py)
  - {category: Magnitudes, name: Between, token: BETWEEN, values: [between]}
  # a reading that moves past a number: "if the left distance exceeds 30 inches", "… drops below 20 inches"
  - {category: Magnitudes, name: Rising past, tokens: [IS, GREATER, THAN], values: [exceeds, exceed, goes above, go above, goes over, go over, gets above, get above, rises above, rise above, climbs above, climb above]}
  - {category: Magnitudes, name: Falling past, tokens: [IS, LESS, THAN], values: [drops below, drop below, drops under, drop under, falls below, fall below, falls under, fall under, goes below, go below, goes under, go under, gets below, get below, gets under, get under, dips below, dip below]}

  # the signs a programmer writes: "if the front distance < 10 inches", "… >= 30 inches"
  - {category: Magnitudes, name: Less-than sign, tokens: [LESS, THAN], values: ["<"]}
  - {category: Magnitudes, name: Greater-than sign, tokens: [GREATER, THAN], values: [">"]}
  - {category: Magnitudes, name: At-most sign, token: ATMOST, value: less_equal, values: ["<=", "=<", "≤"]}
  - {category: Magnitudes, name: At-least sign, token: ATLEAST, value: greater_equal, values: [">=", "=>", "≥"]}
  - {category: Magnitudes, name: Equals sign, token: EQUAL, value: equal, values: ["=", "=="]}
  - {category: Magnitudes, name: Not-equal sign, tokens: [NOT, EQUAL], values: ["!=", "≠", "<>"]}

  # ---- Conditionals
  - {category: Conditionals, name: Inverted Conditionals, token: UNTIL, value: until, values: [until, till, til, up until, until such time as]}
  - {category: Conditionals, name: Normal Conditionals, token: WHILE, value: while, values: [while, as long as, whilst, for as long as, so long as]}
  - {category: Conditionals, name: Wait Conditionals, token: WHEN, value: when, values: [when, after, as soon as, once, upon, the moment, the instant]}
  - {category: Conditionals, name: On seeing, tokens: [WHEN, SEE], values: [on seeing, on spotting, on detecting, on sighting]}
  - {category: Conditionals, name: Check Conditionals, token: IF, value: if, values: [if, in case, only if, if and only if, if and when, provided, provided that, providing, providing that, assuming, assuming that, given that, in the event that, supposing, supposing that, should you, check whether, check if, see if, see whether, find out whether, find out if, test whether, test if, determine whether, determine if]}
  - {category: Conditionals, name: Negated Conditionals, token: UNLESS, value: unless, values: [unless, except if, except when]}
  - {category: Conditionals, name: Alternative, token: OTHERWISE, value: otherwise, values: [otherwise, else, or else, if not]}
  - {category: Conditionals, name: Else if as programs write it, tokens: [OTHERWISE, IF], values: [elif, elsif, elseif]}
  # after a choice of two ("… turn left; if not, turn right if you can; if neither, move forward"):
  # the last branch; `if neither the front nor …` is a condition and stays an error
  - {category: Conditionals, name: Neither alternative, token: OTHERWISE, value: otherwise, values: ["if neither ,", if neither is possible, if neither works, if neither is true, if neither can, if neither of these, if neither of them, "if none of these", "if none of them"]}
  - {category: Conditionals, name: Continuation, token: ALSO, value: also, values: [also, additionally, in addition, and also, as well]}
  # "Check whether the car can turn left. If so, turn left.": the test asked, then its branch, as one
  # `if` (more of the branch the sentence before opened; with no test open there, an error: nlgraph/ir/blocks.py)
  - {category: Conditionals, name: If so, token: ALSO, value: if so, values: [if so, if yes, if that is the case, if this is the case, if it is the case, "if that's the case", if that is so, if this is so, if it is so]}

  # ---- Macros
  - {category: Macros, name: Avoid Action, token: AVOID, values: [avoid, evade, dodge, steer clear of, stay away from, keep away from, keep clear of], inflect: verb}
  - {category: Macros, name: Avoid Action, token: AVOID, values: [avoid hitting, avoids hitting, avoid crashing into, avoids crashing into, avoid bumping into, avoids bumping into, avoid colliding with, avoids colliding with, avoid running into, avoids running into]}
  - {category: Macros, name: Capability Action, token: CAN, values: [can, able, able to, is able to, could, may, possible to, is possible to, it is possible to, has room to, has enough room to, has space to, has enough space to, there is room to, there is enough room to, there is space to, there is enough space to, "there's room to", "there's enough room to", "there's space to", "there's enough space to"]}
  # with nothing after them, only in "turn left if there is room" (the turn is tested: nlgraph/grammar/keyterms.py)
  - {category: Macros, name: Capability Action, token: CAN, values: [there is room, there is enough room, there is space, there is enough space, possible, it is possible, are able to, are able]}
  # "if there is room on the left": the turn's test (table 4.2), as "if there is room to turn left"
  - {category: Macros, name: Room on a side, tokens: [CAN, TURN], values: [there is room on the, there is room to the, there is room on your, there is room to your, there is enough room on the, there is enough room to the, there is enough room on your, there is enough room to your, there is space on the, there is space to the, there is space on your, there is space to your, there is enough space on the, there is enough space to the, there is enough space on your, there is enough space to your, "there's room on the", "there's room to the", "there's room on your", "there's room to your", "there's space on the", "there's space to the", "there's space on your", "there's space to your", "there's enough room on the", "there's enough room to the", "there's enough room on your", "there's enough room to your", "there's enough space on the", "there's enough space to the", "there's enough space on your", "there's enough space to your", has room on the, has room to the, has enough room on the, has enough room to the, has space on the, has space to the, has enough space on the, has enough space to the, has room on its, has room to its, has enough room on its, has enough room to its, has space on its, has space to its, has enough space on its, has enough space to its, have room on your, have room to your, have enough room on your, have enough room to your, have space on your, have space to your, have enough space on your, have enough space to your, have room on the, have room to the, have enough room on the, have enough room to the, have space on the, have space to the, have enough space on the, have enough space to the]}
  - {category: Macros, name: No room on a side, tokens: [CAN, NOT, TURN], values: [there is no room on the, there is no room to the, there is no room on your, there is no room to your, there is no space on the, there is no space to the, there is no space on your, there is no space to your, "there isn't room on the", "there isn't room to the", "there isn't room on your", "there isn't room to your", "there isn't enough room on the", "there isn't enough room to the", "there isn't enough room on your", "there isn't enough room to your", "there isn't space on the", "there isn't space to the", "there isn't space on your", "there isn't space to your", "there isn't enough space on the", "there isn't enough space to the", "there isn't enough space on your", "there isn't enough space to your", there is not enough room on the, there is not enough room to the, there is not enough room on your, there is not enough room to your, there is not enough space on the, there is not enough space to the, there is not enough space on your, there is not enough space to your, "there's no room on the", "there's no room to the", "there's no room on your", "there's no room to your", "there's no space on the", "there's no space to the", "there's no space on your", "there's no space to your", has no room on the, has no room to the, has no space on the, has no space to the, has not enough room on the, has not enough room to the, has not enough space on the, has not enough space to the, has no room on its, has no room to its, has no space on its, has no space to its, has not enough room on its, has not enough room to its, has not enough space on its, has not enough space to its, have no room on your, have no room to your, have no space on your, have no space to your, have not enough room on your, have not enough room to your, have not enough space on your, have not enough space to your, have no room on the, have no room to the, have no space on the, have no space to the, have not enough room on the, have not enough room to the, have not enough space on the, have not enough space to the]}
  - {category: Macros, name: Existence Action, token: EXISTS, values: [exists, exist, there is, there are, there's]}
  - {category: Macros, name: Existence Action (copula), token: IS, values: [is, are, be, being, becomes, stays, remains, remain]}
  - {category: Macros, name: Collision Action, token: HIT, values: [hit, hits, bump into, bumps into, bump, bumps, crash into, crashes into, collide with, collides with, run into, runs into, touch, touches, about to hit, is about to hit, are about to hit, going to hit, is going to hit, are going to hit]}
  # "until you reach the wall": where the car is about to hit it (the `hit` macro: 10 inches short)
  - {category: Macros, name: Reaching, token: HIT, values: [reach, reaches, reaching, get to, gets to, getting to, come to, comes to, coming to]}
  - {category: Macros, name: Sight Action, token: SEE, values: [see, sees, detect, detects, spot, spots, find, finds, notice, notices, seeing, detecting, seen, detected, spotted, found, noticed, sighted, seen by the camera, detected by the camera, spotted by the camera, visible to the camera, in view of the camera, visible, in view, in sight, in the picture, comes into view, come into view, comes into sight, come into sight, appears, appear, shows up, show up, on camera, on the camera, on screen, shows up on camera, show up on camera, shows up on the camera, show up on the camera, appears on camera, appear on camera, appears on the camera, appear on the camera]}
  - {category: Macros, name: Sight Action (passive), token: SEE, values: [can be seen, could be seen, can be spotted, can be detected, can be seen by the camera, can be spotted by the camera, can be detected by the camera]}
  - {category: Macros, name: "Sight Action (passive, negated)", tokens: [NOT, SEE], values: [out of sight, out of view, fails to see, fail to see, cannot be seen, can not be seen, can't be seen, could not be seen, couldn't be seen, cannot be spotted, can not be spotted, can't be spotted, cannot be detected, can not be detected, can't be detected, cannot be seen by the camera, can not be seen by the camera, can't be seen by the camera, cannot be spotted by the camera, can't be spotted by the camera, cannot be detected by the camera, can't be detected by the camera]}

  # ---- Negations
  - {category: Negations, name: Negations, token: NOT, values: [not, "no", never, haven't, don't, doesn't, does not, do not, has not, hasn't, have not, no longer, not any more, not anymore]}
  - {category: Actions, name: Backing up, tokens: [MOVE, BACKWARD], values: [back up, backs up, backing up, backed up]}
  - {category: Actions, name: Reversing, tokens: [MOVE, BACKWARD], values: [reverse], inflect: verb}
  - {category: Actions, name: Left turn, tokens: [TURN, LEFT], values: [make a left turn, make a left, take a left turn, take a left, hang a left, do a left turn, a left turn, make another left turn, make another left, take another left turn, take another left, do another left turn, another left turn, left turn]}
  - {category: Actions, name: Right turn, tokens: [TURN, RIGHT], values: [make a right turn, make a right, take a right turn, take a right, hang a right, do a right turn, a right turn, make another right turn, make another right, take another right turn, take another right, do another right turn, another right turn, right turn]}
  # "take the first left": drive on until the car can turn left (the can_turn test, table 4.2), then turn
  - {category: Actions, name: First left, tokens: [MOVE, FORWARD, AND, TURN, LEFT, WHEN, CAN], values: [take the first left, take the next left, take the first left turn, take the next left turn, turn left at the first opening, turn left at the next opening, make the first left, make the next left]}
  - {category: Actions, name: First right, tokens: [MOVE, FORWARD, AND, TURN, RIGHT, WHEN, CAN], values: [take the first right, take the next right, take the first right turn, take the next right turn, turn right at the first opening, turn right at the next opening, make the first right, make the next right]}
  - {category: Actions, name: U-turn, tokens: [TURN, AROUND], values: [u-turn, u turn, uturn, make a u-turn, do a u-turn, make a u turn, do a u turn, turn back, turn round]}
  - {category: Negations, name: Nothing, tokens: [NOT, OBSTACLE], values: [nothing, no obstacle, no obstacles]}
  - {category: Negations, name: Negated Existence, tokens: [EXISTS, NOT], values: ["there isn't", "there aren't"]}
  # an opening is where no wall stands within the `exists` macro's reach: "until there is an opening on the left"
  - {category: Negations, name: Opening, tokens: [EXISTS, NOT, OBSTACLE], values: [there is an opening, "there's an opening", there is a gap, "there's a gap", there is an open space]}
  - {category: Negations, name: Negated Copula, tokens: [IS, NOT], values: ["isn't", "aren't", is not, are not, "is no", "are no"]}
  - {category: Negations, name: Negated Capability, tokens: [CAN, NOT], values: [cannot, "can't", can not, "couldn't", could not, unable to, not able to, is unable to, is not able to, has no room to, has no space to, has not enough room to, there is no room to, there is no space to, there is not enough room to, "there isn't room to", "there isn't enough room to", does not have room to, does not have enough room to, "doesn't have room to", "doesn't have enough room to", "there's no room to", "there's no space to", "there's not enough room to", "there's not enough space to", "there isn't space to", "there isn't enough space to"]}

  # ---- Quantities (variables of the message broker and sensors)
  - {category: Quantities, name: Left distance, token: VAR, value: left_distance, values: [left distance, distance on the left, distance to the left, left side distance, distance to the left wall, left wall distance, how far the left wall is, how far away the left wall is, how far the wall on the left is]}
  - {category: Quantities, name: Right distance, token: VAR, value: right_distance, values: [right distance, distance on the right, distance to the right, right side distance, distance to the right wall, right wall distance, how far the right wall is, how far away the right wall is, how far the wall on the right is]}
  - {category: Quantities, name: Forward distance, token: VAR, value: forward_distance, values: [forward distance, front distance, distance ahead, distance in front, distance to the wall, distance from the wall, distance to the obstacle, distance from the obstacle, distance to the barrier, front sensor, forward sensor, front sonar, forward sonar, front ultrasonic sensor, front ultrasonic, how far the wall ahead is, how far away the wall ahead is, how far the front wall is, how far the wall in front is]}
  - {category: Quantities, name: Back distance, token: VAR, value: back_distance, values: [back distance, rear distance, backward distance, distance behind the car, distance behind the rover, distance behind the robot, distance behind the vehicle, distance behind it, distance behind, back sensor, rear sensor, back sonar, rear sonar, back ultrasonic sensor, rear ultrasonic sensor, how far the wall behind is, how far the back wall is]}
  - {category: Quantities, name: Measurement value, token: VAR, value: measurement_value, values: [measurement value, measurement distance, measured value, measured distance, measurement, reference distance, reference value]}
  - {category: Quantities, name: Speed, token: VAR, value: speed, values: [speed, speed of the car, velocity, car speed, movement speed]}

  # ---- Repetition (the thesis's future work: "for loop" with counts and timing)
  - {category: Repetition, name: Keep, token: KEEP, value: keep, values: [keep, continue, carry on, keep on, go on], inflect: verb}
  # "turn right 5 degrees repeatedly until C" is "keep turning right 5 degrees until C"; with no
  # condition after it, an error (how many times?) (nlgraph/grammar/rewrite.py)
  - {category: Repetition, name: Repeatedly, token: REPEATEDLY, values: [repeatedly, over and over, over and over again, again and again, time and again]}
  # a turn begun has no end of its own: `start turning left` turns on, as `keep turning left` does, not the
  # default 90° (`start` elsewhere is filler: `start moving forward`, `start by turning left`)
  - {category: Repetition, name: Start turning, tokens: [KEEP, TURN], values: [start turning, starts turning, begin turning, begins turning, start to turn, starts to turn, begin to turn, begins to turn, start rotating, begin rotating, start to rotate, begin to rotate, start spinning, begin spinning, start to spin, begin to spin]}
  # `do so` stands for an action: the one a `can` condition just tested ("if the car can turn left, do so"),
  # never skipped; anywhere else it is an error (nlgraph/grammar/rewrite.py)
  - {category: Repetition, name: Do so, token: DO_SO, values: [do so, do it, do that]}
  - {category: Repetition, name: Repeat, token: REPEAT, value: repeat, values: [repeat, do this, do the following, do these steps, keep doing this, keep doing the following, keep doing these steps, keep repeating, keep on doing the following, continue doing the following, continue to do the following], inflect: verb}
  - {category: Repetition, name: Times, token: TIMES, value: times, values: [times, time]}
  # `N times` is read as one COUNT term; these say it in one word
  - {category: Repetition, name: Twice, token: COUNT, value: "2.0", values: [twice, two times over]}
  - {category: Repetition, name: Thrice, token: COUNT, value: "3.0", values: [thrice]}
  # `once` before the sentence's end, a comma or `and`/`then` says one time, as without it ("turn
  # left once"); before a condition it is `when` ("once the camera sees the ball, stop")
  # Words that ask for a repetition or a reading nlgraph does not guess: always an error (E208),
  # whose help is the entry's value. A user's lexicon can refuse words the same way.
  - {category: Refused, name: Every time, token: REFUSED, value: "`when …` acts once, the first time its condition holds; to act every time it holds, test it inside a loop: `while the camera does not see the ball, if the forward distance is less than 20 inches, turn left`; a loop's body runs on every pass by itself, so there leave `each time` out", values: [whenever, every time, each time]}
  - {category: Refused, name: Endless, token: REFUSED, value: "nlgraph runs nothing without an end: say how many times or until when, e.g. `repeat 3 times, turn left` or `until the camera sees the ball, turn left 10 degrees`", values: [forever, for ever, always, continuously, continually, constantly, endlessly, every, each]}
  - {category: Refused, name: Which sensor, token: REFUSED, value: "the rover has three ultrasonic sensors: say which: `the front sensor` (the forward distance), `the back sensor` (the back distance), or the pan head's, facing a side: `the left distance`, `the right distance`", values: [sensor, sonar, ultrasonic sensor, distance sensor, range sensor]}
  - {category: Refused, name: Which distance, token: REFUSED, value: "say which sensor's distance: `the forward distance` (the front sensor), `the left distance` or `the right distance` (the pan head's sensor, facing that side), `the back distance`; `the distance to the wall` is the forward distance", values: [distance]}
  - {category: Refused, name: Distances, token: REFUSED, value: "name one distance at a time (`the left distance`, `the right distance`, `the forward distance`, `the back distance`); for two, write two conditions: `if the left distance is less than 10 inches and the right distance is less than 10 inches`", values: [distances]}
  - {category: Refused, name: Seen before, token: REFUSED, value: "the camera's test is what it sees now, not what it saw before (nlgraph keeps no memory of it): write `if the camera sees the ball`, or store the moment yourself in a loop", values: [has seen, have seen, had seen, saw, has spotted, has detected, has found, has not seen, hasn't seen, have not seen, haven't seen, had not seen, hadn't seen, has never seen, have never seen, has not yet seen, has yet to see, has not spotted, hasn't spotted, has not found, hasn't found, has not detected, hasn't detected]}
  - {category: Refused, name: Past tense, token: REFUSED, value: "nlgraph tests what is true now, not what happened before: write `does not` (`if the camera does not see the ball`)", values: [did, did not, didn't]}
  - {category: Refused, name: Now and then, token: REFUSED, value: "nlgraph does not guess how often: say how many times or when, e.g. `repeat 3 times, move forward 1 foot, stop` or `if the forward distance is less than 20 inches, turn left`", values: [now and then, now and again, every so often, from time to time, occasionally, sometimes, at times, periodically]}
  - {category: Refused, name: Around and around, token: REFUSED, value: "say how many turns: `turn around twice` (two half turns) or `turn left 360 degrees`", values: [around and around, round and round, around and round]}
  - {category: Refused, name: As it goes, token: REFUSED, value: "a test measures the distance it needs on every pass by itself (`move forward until the left distance is more than 30 inches` measures it as it waits); to measure during a drive say so in a loop: `while the left distance is less than 30 inches, get the left distance, move forward`", values: [as you go, as it goes, as you drive, as it drives, as you move, as it moves, as you travel, as it travels, along the way]}
  - {category: Refused, name: Spin around, token: REFUSED, value: "`spin around` may mean half a turn (to face the other way) or a whole one (a spin on the spot): write `turn around` (half a turn, 180 degrees) or `turn left 360 degrees` (a whole one)", values: [spin around, spins around, spinning around, spin round, spins round, spinning round, spin in a circle, spins in a circle, spin a circle, spin in place, spins in place, spin on the spot, spin the car around, spin the rover around, spin the robot around, spin the vehicle around, spin car around, spin rover around, spin robot around]}
  # "look for the ball by turning right 5 degrees [at a time]" is "turn right 5 degrees until the camera sees the
  # ball" (rewrite's _search_by); with anything else after `by` it is refused, its value saying how to write it
  - {category: Actions, name: Searching by, token: SEARCH_BY, value: "`… by` reads one motion to repeat until the camera sees the ball, with its amount and nothing joined to it: `look for the ball by turning right 5 degrees`; for more, say it with `until`: `until the camera sees the ball, turn right 5 degrees, move forward 2 inches`", values: [look for the ball by, look for the orange ball by, search for the ball by, search for the orange ball by, hunt for the ball by, hunt for the orange ball by], inflect: verb}
  - {category: Refused, name: Searching, token: REFUSED, value: "nlgraph does not search by itself: say how to look and until when, e.g. `turn right 5 degrees until the camera sees the ball` or `follow the maze until you see the ball`", values: [search for, searches for, search, look for, looks for, hunt for, go find, go and find, seek]}
  - {category: Refused, name: Around an obstacle, token: REFUSED, value: "nlgraph plans no path around an obstacle: `avoid the wall` turns toward the side with more room (thesis table 4.1) and stops there; to pass it, say the steps, e.g. `avoid the wall, move forward 2 feet, turn right`", values: [go around, goes around, drive around, drives around, move around, moves around, get around, gets around, navigate around, steer around, get past, go past, drive past, move past]}
  - {category: Refused, name: Contraction without its apostrophe, token: REFUSED, value: "a `not` written without its apostrophe (`cant`, `dont`, `isnt`): write `can't`, `don't`, `isn't` or the words in full (`cannot`, `do not`, `is not`); nlgraph does not guess it, as read without its `not` it would test the opposite", values: [cant, dont, doesnt, isnt, arent, wont, couldnt, shouldnt, wasnt, werent, hasnt, havent]}
  - {category: Refused, name: Ball of another colour, token: REFUSED, value: "the ball tracking node finds the orange ball of the thesis's missions only (docs/sim.md), so a ball of another colour is never seen: write `the orange ball` or `the ball`", values: [red ball, green ball, blue ball, yellow ball, white ball, black ball, purple ball, pink ball, brown ball, grey ball, gray ball, violet ball, tennis ball]}
  # `before`: "Before turning left, move forward" is "move forward, then turn left", read only around whole actions
  # (nlgraph/grammar/rewrite.py, as `after` is); anywhere else an error
  - {category: Connectives, name: Before, token: BEFORE, value: before, values: [before, prior to]}
  - {category: Refused, name: Neither nor, token: REFUSED, value: "write each condition with its own `not`, joined by `and`: `if the left distance is not less than 10 inches and the right distance is not less than 10 inches`", values: [neither, nor]}
  - {category: Refused, name: Out of order, token: REFUSED, value: "nlgraph runs the actions in the order they are written: say them in the order they happen, e.g. `move forward for 2 seconds, then turn left`", values: [beforehand, having, but first]}
  - {category: Refused, name: Again, token: REFUSED, value: "write the action out again, or say how many times: `turn left twice`, `repeat 3 times, move forward 1 foot, turn left`", values: [again]}
  - {category: Refused, name: Later, token: REFUSED, value: "this says the action comes after a wait, and nlgraph does not guess how long or from when: write the wait as its own step, e.g. `wait 2 seconds, then turn left`", values: [later, in a moment, in a while, shortly]}

  # ---- What was just measured: resolved like `it` (nlgraph/grammar/keyterms.py), an error where it cannot be
  - {category: Pronouns, name: What was measured, token: MEASURED, values: [that reading, this reading, the reading, that value, this value, that distance, this distance]}  # not `that measurement`: the measurement value

  # ---- Speeds (percent of top speed) for one motion
  - {category: Speeds, name: Slow, token: PACE, value: "25", values: [slowly, slow, at low speed, at a slow speed, gently, carefully]}
  - {category: Speeds, name: Half, token: PACE, value: "50", values: [at half speed, half speed, at medium speed, at normal speed]}
  - {category: Speeds, name: Fast, token: PACE, value: "100", values: [quickly, fast, rapidly, at full speed, full speed, at top speed, top speed, at high speed, at maximum speed]}

  # ---- Connectives
  - {category: Connectives, name: Comma, token: COMMA, values: [",", ";", ":"]}
  - {category: Connectives, name: As, token: AS, values: [as, in]}  # "store the left distance as (in) the measurement value"
  - {category: Connectives, name: And, token: AND, values: [and, "&", then, and then, "& then", after that, and after that, next, and next, afterwards, and afterwards, after this, after which, followed by, when that is done, once that is done, when this is done, once this is done, when that's done, once that's done, when done, once done, when finished, once finished, when that is finished, once that is finished,
    # "continue by turning left" says what comes next, not to keep turning (`continue` alone is `keep`)
    continue by, continuing by, carry on by, go on by, proceed by]}
  - {category: Connectives, name: Or, token: OR, values: [or]}
  # read only right after `… for 5 seconds or until C`, which it restates; anywhere else an error
  # (nlgraph/grammar/rewrite.py)
  # "… or 5 seconds pass": read only right after `or N seconds` at the end of an `until` (nlgraph/grammar/rewrite.py)
  - {category: Connectives, name: Time passes, token: ELAPSED, values: [pass, passes, have passed, has passed, elapse, elapses, have elapsed, has elapsed, go by, goes by, have gone by, has gone by]}
  - {category: Connectives, name: Whichever comes first, token: FIRST_OF, values: [whichever comes first, whichever happens first, whichever is first, whichever comes sooner, whichever happens sooner, whichever is sooner, whichever is earlier, whichever comes earlier]}
  - {category: Connectives, name: For, token: FOR, values: [for, during]}
  - {category: Connectives, name: To, token: TO, values: [to, toward, towards, into, to face]}
  - {category: Connectives, name: From, token: FROM, values: [from, away from, of]}
  - {category: Connectives, name: Using, token: USING, values: [using, with, at, keeping, at a distance of, keeping a distance of, with a distance of]}

# Filler: words that carry no meaning for the rover, skipped without a warning. Only words whose
# absence could never change what a sentence does belong here; any other word that is not a key
# term is an error (E208), so a mission never runs something its words did not say. A negation,
# number, unit, direction, side, repetition, speed, conjunction or condition word must never be
# filler.
filler: [the, a, an, should, please, must, will, shall, would, now, you, your, its, it, itself,
         that, this, these, those, by, of the car, of the rover, of the robot, "car's", "rover's", "robot's", "vehicle's", just, very,
         first, firstly, secondly, thirdly, finally, lastly, need to, needs to, has to, have to, want to, wants to, let, lets, "let's", make sure, make sure that,
         make sure to, make sure you, be sure to, remember to, do not forget to, "don't forget to", start, starts, starting, begin, begins, beginning, us, me,
         we, i, so, has, have, had, do, does, been, there, here, value of, direction,
         instruction, program, step, okay, ok, alright, all right, simply, either, both, now then, kindly, can you, could you, i want you to,
         i would like you to, in place, on the spot, the following, the following steps,
         # an order passed on to the rover: "tell the rover to stop" (`make the car turn left`: nlgraph/grammar/keyterms.py)
         tell the car to, tell the rover to, tell the robot to, tell the vehicle to, ask the car to, ask the rover to, ask the robot to, ask the vehicle to, get the car to, get the rover to, get the robot to, get the vehicle to, want the car to, want the rover to, want the robot to, want the vehicle to, instruct the car to, instruct the rover to, instruct the robot to, instruct the vehicle to, command the car to, command the rover to, command the robot to, command the vehicle to, order the car to, order the rover to, order the robot to, order the vehicle to]
