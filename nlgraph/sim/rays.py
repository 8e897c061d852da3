"""Ray casting against the world's static geometry with numpy, many rays at once.

The ultrasonic cones and the camera's columns are cast here rather than one pymunk query per
ray: a frame's 160 columns cost one vectorised intersection instead of 160 Python calls. Walls are
the rectangles of their thickness (pymunk's rounded ends differ by at most half a thickness),
boxes their four sides, the ball its circle.
"""

from __future__ import annotations

import math

import numpy as np

from nlgraph.sim.world import World


INDEX_FROM = 64  # edges: below this, testing them all is cheaper than choosing


class RayCaster:
    def __init__(self, world: World):
        edges = []
        half = world.wall_thickness / 2
        for w in world.walls:
            length = math.hypot(w.x2 - w.x1, w.y2 - w.y1)
            if length == 0:
                continue
            ux, uy = (w.x2 - w.x1) / length, (w.y2 - w.y1) / length
            nx, ny = -uy * half, ux * half
            ax, ay, bx, by = w.x1 - ux * half, w.y1 - uy * half, w.x2 + ux * half, w.y2 + uy * half
            corners = [(ax + nx, ay + ny), (bx + nx, by + ny), (bx - nx, by - ny), (ax - nx, ay - ny)]
            edges += [(*corners[k], *corners[(k + 1) % 4]) for k in range(4)]
        for b in world.boxes:
            corners = [(b.x, b.y), (b.x + b.width, b.y), (b.x + b.width, b.y + b.height), (b.x, b.y + b.height)]
            edges += [(*corners[k], *corners[(k + 1) % 4]) for k in range(4)]
        segments = np.array(edges, dtype=float).reshape(-1, 4)
        self.p = segments[:, 0:2]
        self.e = segments[:, 2:4] - segments[:, 0:2]
        # each edge's bounding box, so a cast tests only the edges near its rays (a big world costs
        # little more than a small one)
        self.low = np.minimum(segments[:, 0:2], segments[:, 2:4])
        self.high = np.maximum(segments[:, 0:2], segments[:, 2:4])
        ball = world.ball
        self.ball = None if ball is None else (ball.x, ball.y, ball.radius)

    def cast(self, ox, oy, angles, max_range: float) -> tuple[np.ndarray, np.ndarray]:
        """Distances along each ray (max_range where nothing is hit) and whether the ball is the
        first thing hit. `ox`, `oy` are scalars or one origin per ray."""
        angles = np.asarray(angles, dtype=float)
        dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
        p, e = self.p, self.e
        if len(p) > INDEX_FROM:
            xs = np.asarray(ox, dtype=float) + np.zeros(len(angles))
            ys = np.asarray(oy, dtype=float) + np.zeros(len(angles))
            ends_x, ends_y = xs + dx[:, 0] * max_range, ys + dy[:, 0] * max_range
            near = ((self.high[:, 0] >= min(xs.min(), ends_x.min())) & (self.low[:, 0] <= max(xs.max(), ends_x.max()))
                    & (self.high[:, 1] >= min(ys.min(), ends_y.min())) & (self.low[:, 1] <= max(ys.max(), ends_y.max())))
            p, e = p[near], e[near]
        wx = p[None, :, 0] - np.asarray(ox, dtype=float).reshape(-1, 1)
        wy = p[None, :, 1] - np.asarray(oy, dtype=float).reshape(-1, 1)
        ex, ey = e[None, :, 0], e[None, :, 1]
        denom = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (wx * ey - wy * ex) / denom
            t = (wx * dy - wy * dx) / denom
        hit = (np.abs(denom) > 1e-12) & (u >= 0) & (t >= 0) & (t <= 1)
        distance = np.where(hit, u, np.inf).min(axis=1) if p.size else np.full(len(angles), np.inf)
        on_ball = np.zeros(len(angles), dtype=bool)
        if self.ball is not None:
            cx, cy, r = self.ball
            qx = cx - np.asarray(ox, dtype=float)
            qy = cy - np.asarray(oy, dtype=float)
            b = dx[:, 0] * qx + dy[:, 0] * qy
            disc = b * b - (qx * qx + qy * qy - r * r)
            with np.errstate(invalid="ignore"):
                near = b - np.sqrt(disc)
            ball_hit = (disc >= 0) & (near >= 0) & (near < distance)
            distance = np.where(ball_hit, near, distance)
            on_ball = ball_hit
        return np.minimum(distance, max_range), on_ball & (distance < max_range)
