"""What the front and back sensors heard, kept where it was heard: the safety stop's memory.

A sonar reading says that something lies at that range somewhere in the sensor's cone, and that
nothing lies nearer anywhere in it. The cone is 15° wide, so close to the rover it is narrower than
the rover: a ball or a box corner that the cone saw at 25 in, just off the rover's path, leaves the
cone as the rover comes nearer and would meet the rover's side unseen. The memory keeps the arc of
every echo (it cannot tell where on the arc the echo came from), in the rover's dead-reckoned frame,
and rubs out the parts a later ping sees through (a nearer thing there would have answered). What
is left and lies within the rover's width of its path is still ahead of it, though no sensor hears
it any more (the occupancy-grid reasoning of Moravec and Elfes, with arcs instead of cells).
"""

from __future__ import annotations

import math
from collections import deque

HALF_CONE = 7.5  # degrees: the HC-SR04's 15° cone (tested against the sensors' model)
ARC_POINTS = 7  # points kept across an echo's arc
SENSOR_OFFSET = 5.0  # inches from the rover's centre to its front and back sensors (half its length)
SWEPT_HALF_WIDTH = 3.7 + 0.4  # the rover's outline (3.5 in and its 0.2-in shell) and 0.4 in: an echo at a cone's edge must not
# drift in and out of the path with the heading's noise (1.3° at 18 in; docs/sim.md)
SEEN_THROUGH = 1.0  # inches nearer than a reading that a remembered point must lie to be rubbed out (noise)
KEEP_TRAVEL = 40.0  # inches of driving after which a ping or a point is forgotten (dead reckoning drifts)
KEEP_TURN = 360.0 + 2 * HALF_CONE  # degrees of turning after which one is forgotten: a turn in place that has come
# full circle has heard all around it again, and its memory would otherwise grow with every ping it makes
LOST_MARGIN = 3.0  # inches nearer than the reading: a remembered thing the cone has lost, not the echo it hears
NEAR = 40.0  # inches: farther echoes are not kept (the rover reaches nothing that far before it hears it again)
NEAR_IN_A_TURN = 20.0  # inches: nearer echoes heard turning in place are kept (docs/sim.md: farther arcs the turn's
# last ping leaves at its cone's edges, which no ping of the drive after it covers, stopped turns to come)


_HALF_CONE_RADIANS = math.radians(HALF_CONE)


def _seen_through(pings, px: float, py: float) -> bool:
    """Whether any of these pings (sensor x, y, cos, sin of its facing, reading) would have answered
    nearer than its reading had something stood at (px, py): the point lies in its cone, nearer.
    (One loop rather than a call per ping: the memory tests thousands of points and pings a run.)"""
    for x, y, c, s, reading in pings:
        dx, dy = px - x, py - y
        ahead = dx * c + dy * s
        if ahead > 0 and math.hypot(dx, dy) < reading - SEEN_THROUGH \
                and abs(math.atan2(-dx * s + dy * c, ahead)) <= _HALF_CONE_RADIANS:
            return True
    return False


class EchoMemory:
    """Remembered echo points (x, y, odometer when heard) in the dead-reckoned frame, and the
    recent pings (with the odometer) that tell where nothing stands."""

    def __init__(self) -> None:
        self.points: list[tuple[float, float, float, float]] = []  # x, y, odometer and turned when heard
        self.pings: deque[tuple[tuple[float, float, float, float, float], float, float]] = deque()
        self.turned = 0.0  # degrees turned in all, either way, from ping to ping
        self.facing: float | None = None

    def clear(self) -> None:
        self.points.clear()
        self.pings.clear()

    def hear(self, x: float, y: float, facing: float, reading: float, odometer: float, near: float = NEAR) -> None:
        """A ping from a sensor at (x, y) facing `facing` degrees that read `reading` inches. The
        world stands still, so any ping, earlier or later, that saw through a point rubs it out."""
        if self.facing is not None:
            self.turned += abs((facing - self.facing + 180.0) % 360.0 - 180.0)
        self.facing, turned = facing, self.turned
        a = math.radians(facing)
        ping = (x, y, math.cos(a), math.sin(a), reading)
        pings = self.pings
        while pings and (odometer - pings[0][1] > KEEP_TRAVEL or turned - pings[0][2] > KEEP_TURN):
            pings.popleft()
        if self.points:
            this_ping = (ping,)
            self.points = [point for point in self.points if odometer - point[2] <= KEEP_TRAVEL
                           and turned - point[3] <= KEEP_TURN and not _seen_through(this_ping, point[0], point[1])]
        if reading < near:
            half = _HALF_CONE_RADIANS
            earlier = [earlier for earlier, _, _ in self.pings]
            for k in range(ARC_POINTS):
                b = a + half * (2 * k / (ARC_POINTS - 1) - 1)
                px, py = x + reading * math.cos(b), y + reading * math.sin(b)
                if not _seen_through(earlier, px, py):
                    self.points.append((px, py, odometer, turned))
        self.pings.append((ping, odometer, turned))

    def ahead(self, x: float, y: float, facing: float) -> float | None:
        """How far ahead of a sensor at (x, y) facing `facing` the nearest remembered point lies that
        the rover would sweep driving on that way (None when there is none)."""
        a = math.radians(facing)
        c, s = math.cos(a), math.sin(a)
        nearest = None
        for px, py, _, _ in self.points:
            dx, dy = px - x, py - y
            forward, side = dx * c + dy * s, -dx * s + dy * c
            if forward > 0 and abs(side) < SWEPT_HALF_WIDTH and (nearest is None or forward < nearest):
                nearest = forward
        return nearest
