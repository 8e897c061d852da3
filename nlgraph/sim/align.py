"""Which way the wall a follow runs along goes, as the pan sensor hears it: the heading that
straight moves hold (the movement node's, from the IMU) is turned to it.

A rover set down askew holds the start's heading on every straight move, and each completed turn
keeps the error, so a follow's veers, which bend only 8° off that heading, cannot correct more
than 8° of it and later straight moves drift into a wall. Along a wall the side distance tells the
angle: over a stretch of travel it changes by sin(heading - wall) per inch. Only while following
(a veer among the moves: a plain `move forward` keeps its heading whatever it passes), the pan head
turned to a side, and only over a wall heard without a break (a jump between two pings is an
opening or a wall's end).

One wall can be a little off the others (wall ends jittered by 2 in tilt a 48-in wall by 2-5°), so
the held heading is not turned to the last wall heard but to the mean of every wall measured since
it last started afresh: a rover set down 15° askew is turned by about 15° at the first wall and
stays so; in a maze drawn true, walls tilted either way average out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SPAN = 24.0  # inches of travel the wall's angle is measured over: shorter than a 36-in maze's cell wall beside
# the start, so a rover set down askew is turned before its first opening (docs/sim.md)
ENDS = 5  # pings averaged at either end of the span (the sensor's noise is 0.3 in)
JUMP = 2.0  # inches between two pings 60 ms apart: no wall bends so fast; an opening or a wall's end
FAR = 60.0  # inches: beyond, no wall near enough to follow
NOISE = 3.0  # degrees: a smaller correction is the sensor's noise, or a wall a little off the others
ASKEW = 30.0  # degrees off the held heading: no wall the follow runs along
PAN_OFFSET = 2.0  # the pan head sits 2 in ahead of the rover's centre
WALL_OFFSET = "wall_offset"  # set_movement_data's name for a measured wall (no mission variable has this name)


@dataclass(slots=True)
class _Ping:
    odometer: float
    distance: float  # from the rover's centre
    heading: float  # degrees from the held heading


def _wrap(degrees: float) -> float:
    return (degrees + 180.0) % 360.0 - 180.0


class WallAlignment:
    def __init__(self) -> None:
        self.pings: list[_Ping] = []
        self.following = False  # a veer came among the moves of this stretch

    def reset(self) -> None:
        self.pings.clear()
        self.following = False

    def hear(self, side: int, distance: float, odometer: float, heading: float, held: float,
             veering: bool) -> float | None:
        """One ping of the pan sensor turned to `side` (+1 left, -1 right) while driving on; at the
        end of a whole stretch, how many degrees the wall runs off the `held` heading."""
        if distance > FAR or (self.pings and abs(distance - self.pings[-1].distance) > JUMP):
            self.reset()
            if distance > FAR:
                return None
        self.following |= veering
        off = _wrap(heading - held)
        # turned toward the wall, the head ahead of the centre is nearer it than the centre is
        self.pings.append(_Ping(odometer, distance + side * PAN_OFFSET * math.sin(math.radians(off)), off))
        if self.pings[-1].odometer - self.pings[0].odometer < SPAN or len(self.pings) < 2 * ENDS:
            return None
        first, last = self.pings[:ENDS], self.pings[-ENDS:]
        travelled = sum(p.odometer for p in last) / ENDS - sum(p.odometer for p in first) / ENDS
        nearer = sum(p.distance for p in last) / ENDS - sum(p.distance for p in first) / ENDS
        mean_off = sum(p.heading for p in self.pings) / len(self.pings)
        following = self.following
        self.reset()
        if not following or travelled <= 0:
            return None
        # d(distance)/d(travel) = -sin(heading - wall) with the wall on the left, +sin on the right
        wall_off = mean_off + side * math.degrees(math.asin(max(-1.0, min(1.0, nearer / travelled))))
        return wall_off if abs(wall_off) <= ASKEW else None


class HeadingTrim:
    """The movement node's side: the correction its held heading has had from the walls measured
    since that heading last started afresh (a timed turn ends wherever it got to)."""

    def __init__(self) -> None:
        self.applied = 0.0
        self.skews: list[float] = []  # each wall's offset from the uncorrected heading

    def restart(self) -> None:
        self.applied = 0.0
        self.skews.clear()

    def moved(self, degrees: float) -> None:
        """The held heading was moved by other means (a veer held on and on creeps it)."""
        self.applied += degrees

    def correction(self, wall_off: float) -> float:
        """Degrees to turn the held heading by, now that a wall runs `wall_off` off it."""
        self.skews.append(wall_off + self.applied)
        skew = sum(self.skews) / len(self.skews)
        if abs(skew - self.applied) < NOISE:
            return 0.0
        turn, self.applied = skew - self.applied, skew
        return turn
