"""The 2D world in pymunk, in inches: static walls and boxes, the ball, and the rover.

The rover is a dynamic box dragged by a kinematic control body through a pivot joint and a gear
joint (pymunk's examples/tank.py), so contacts are solved by the physics and the rover cannot
tunnel through walls. Every contact between the rover and anything else is counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from nlgraph.sim.world import ROVER_LENGTH, ROVER_WIDTH, World

ROVER_TYPE, SOLID_TYPE = 1, 2
ROVER_CATEGORY, WORLD_CATEGORY = 0b10, 0b01
RAY_FILTER = pymunk.ShapeFilter(mask=WORLD_CATEGORY)


@dataclass(frozen=True, slots=True)
class RoverSpec:
    """The thesis's car (section 5.2), sized like a small Raspberry Pi rover. Documented in docs/sim.md."""

    length: float = ROVER_LENGTH  # inches
    width: float = ROVER_WIDTH
    top_speed: float = 24.0  # inches per second at speed 100
    acceleration: float = 40.0  # inches per second², both speeding up and braking
    angular_acceleration: float = 8.0  # radians per second²
    pivot_rate: float = 1.2  # radians per second at speed 50: turns pivot in place (skid steer)
    # 0: turns pivot in place. Above 0, a turn drives an arc of this radius (inches) forward, as the
    # thesis's Ackermann car did and its simulated car was set up to match (section 5.2; --turning-radius)
    turning_radius: float = 0.0
    pan_offset: float = 2.0  # the pan head sits this far ahead of the rover's centre


class Physics:
    def __init__(self, world: World, spec: RoverSpec):
        self.spec = spec
        self.space = pymunk.Space()
        self.space.gravity = (0, 0)
        static = self.space.static_body
        radius = world.wall_thickness / 2
        shapes: list[pymunk.Shape] = [pymunk.Segment(static, (w.x1, w.y1), (w.x2, w.y2), radius) for w in world.walls]
        for box in world.boxes:
            corners = [(box.x, box.y), (box.x + box.width, box.y), (box.x + box.width, box.y + box.height),
                       (box.x, box.y + box.height)]
            shapes.append(pymunk.Poly(static, corners))
        self.ball_shape = None
        if world.ball is not None:
            self.ball_shape = pymunk.Circle(static, world.ball.radius, (world.ball.x, world.ball.y))
            shapes.append(self.ball_shape)
        for shape in shapes:
            shape.collision_type = SOLID_TYPE
            shape.filter = pymunk.ShapeFilter(categories=WORLD_CATEGORY)
            shape.friction = 0.6
        self.space.add(*shapes)

        mass = 2.0
        self.body = pymunk.Body(mass, pymunk.moment_for_box(mass, (spec.length, spec.width)))
        self.body.position = (world.start.x, world.start.y)
        self.body.angle = math.radians(world.start.heading)
        rover = pymunk.Poly.create_box(self.body, (spec.length, spec.width), radius=0.2)
        rover.collision_type = ROVER_TYPE
        rover.filter = pymunk.ShapeFilter(categories=ROVER_CATEGORY, mask=WORLD_CATEGORY)
        rover.friction = 0.6
        self.control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.control.position = self.body.position
        self.control.angle = self.body.angle
        pivot = pymunk.PivotJoint(self.control, self.body, (0, 0), (0, 0))
        pivot.max_bias = 0
        pivot.max_force = 20000
        gear = pymunk.GearJoint(self.control, self.body, 0.0, 1.0)
        gear.error_bias = 0
        gear.max_bias = 2.0
        gear.max_force = 50000
        self.space.add(self.body, rover, self.control, pivot, gear)
        self.contacts = 0
        self.touching = 0
        self.space.on_collision(ROVER_TYPE, SOLID_TYPE, begin=self._begin, separate=self._separate)
        self.speed = 0.0  # the commanded forward speed after acceleration limits
        self.turn_rate = 0.0

    def _begin(self, arbiter, space, data) -> None:
        self.contacts += 1
        self.touching += 1

    def _separate(self, arbiter, space, data) -> None:
        self.touching = max(0, self.touching - 1)

    def step(self, speed: float, turn_rate: float, dt: float) -> None:
        """Advance by dt seconds toward the wanted forward speed (in/s) and turn rate (rad/s)."""
        spec = self.spec
        self.speed += max(-spec.acceleration * dt, min(spec.acceleration * dt, speed - self.speed))
        self.turn_rate += max(-spec.angular_acceleration * dt, min(spec.angular_acceleration * dt, turn_rate - self.turn_rate))
        angle = self.body.angle
        self.control.velocity = (self.speed * math.cos(angle), self.speed * math.sin(angle))
        self.control.angular_velocity = self.turn_rate
        self.space.step(dt)

    @property
    def pose(self) -> tuple[float, float, float]:
        x, y = self.body.position
        return x, y, math.degrees(self.body.angle)

    @property
    def forward_velocity(self) -> float:
        angle = self.body.angle
        vx, vy = self.body.velocity
        return vx * math.cos(angle) + vy * math.sin(angle)
