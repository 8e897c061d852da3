"""Sensor models: ultrasonic cones of rays with seeded noise, and a 6-DoF IMU."""

from __future__ import annotations

import math
import numpy as np

from nlgraph.sim.physics import Physics
from nlgraph.sim.rays import RayCaster

CONE_DEGREES = 15.0
CONE_RAYS = 5
MIN_RANGE, MAX_RANGE = 1.0, 160.0  # inches
RANGE_NOISE = 0.3  # inches, standard deviation
HEADING_NOISE = 0.2  # degrees
RATE_NOISE = 0.002  # rad/s
ACCEL_NOISE = 0.5  # in/s²


CONE_OFFSETS = np.radians(np.linspace(-CONE_DEGREES / 2, CONE_DEGREES / 2, CONE_RAYS))


def cone_rays(caster: RayCaster, mounts) -> np.ndarray:
    """The distance along each ray of each (x, y, angle) mount's cone, one row per mount (MAX_RANGE
    where a ray meets nothing). All cones are cast at once."""
    xs = np.repeat([m[0] for m in mounts], CONE_RAYS)
    ys = np.repeat([m[1] for m in mounts], CONE_RAYS)
    angles = (np.array([m[2] for m in mounts])[:, None] + CONE_OFFSETS[None, :]).ravel()
    distances, _ = caster.cast(xs, ys, angles, MAX_RANGE)
    return distances.reshape(len(mounts), CONE_RAYS)


def ultrasonic_readings(caster: RayCaster, mounts, rngs) -> list[float]:
    """HC-SR04-like sensors, one per (x, y, angle) mount: the shortest of a few rays across each
    cone, plus that sensor's noise, clipped to the sensor's range."""
    return readings_of(cone_rays(caster, mounts), rngs)


def readings_of(cones: np.ndarray, rngs) -> list[float]:
    """What sensors with these cones (one row of ray distances each) read, with their noise."""
    readings = []
    for best, rng in zip(cones.min(axis=1), rngs, strict=True):
        if best < MAX_RANGE:
            best += float(rng.normal(0.0, RANGE_NOISE))
        readings.append(float(min(MAX_RANGE, max(MIN_RANGE, best))))
    return readings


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
