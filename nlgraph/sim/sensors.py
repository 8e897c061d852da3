"""Sensor models: ultrasonic cones of rays with seeded noise, and a 6-DoF IMU."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nlgraph.sim.physics import Physics

CONE_DEGREES = 15.0
CONE_RAYS = 5
MIN_RANGE, MAX_RANGE = 1.0, 160.0  # inches
RANGE_NOISE = 0.3  # inches, standard deviation
HEADING_NOISE = 0.2  # degrees
RATE_NOISE = 0.002  # rad/s
ACCEL_NOISE = 0.5  # in/s²


@dataclass(frozen=True, slots=True)
class Ultrasonic:
    """One HC-SR04-like sensor: the shortest of a few rays across its cone."""

    def read(self, physics: Physics, x: float, y: float, angle: float, rng: np.random.Generator) -> float:
        half = math.radians(CONE_DEGREES) / 2
        best = MAX_RANGE
        for k in range(CONE_RAYS):
            ray_angle = angle - half + 2 * half * k / (CONE_RAYS - 1)
            d = physics.ray(x, y, ray_angle, MAX_RANGE)
            if d is not None and d < best:
                best = d
        if best < MAX_RANGE:
            best += float(rng.normal(0.0, RANGE_NOISE))
        return float(min(MAX_RANGE, max(MIN_RANGE, best)))


def imu_reading(physics: Physics, rng: np.random.Generator, previous_velocity: tuple[float, float], dt: float) -> dict:
    """Heading (degrees), yaw rate (rad/s) and body-frame acceleration (in/s²), with noise."""
    _, _, heading = physics.pose
    vx, vy = physics.body.velocity
    ax, ay = (vx - previous_velocity[0]) / dt, (vy - previous_velocity[1]) / dt
    c, s = math.cos(physics.body.angle), math.sin(physics.body.angle)
    noise = rng.normal(0.0, 1.0, 4)
    return {
        "heading": heading + HEADING_NOISE * float(noise[0]),
        "yaw_rate": physics.body.angular_velocity + RATE_NOISE * float(noise[1]),
        "accel_forward": ax * c + ay * s + ACCEL_NOISE * float(noise[2]),
        "accel_left": -ax * s + ay * c + ACCEL_NOISE * float(noise[3]),
    }
