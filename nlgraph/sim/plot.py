"""A top-down PNG of a run, like the thesis's path figures: walls, boxes, the ball, the goal,
the rover's path, and a numbered mark where each instruction began. Drawn with OpenCV."""

from __future__ import annotations

import math

import cv2
import numpy as np

from nlgraph.sim.world import World

SCALE = 3.0  # pixels per inch
MARGIN = 30
MARK_SPACING = 36.0  # inches between two marks of the same instruction


def draw_world(image: np.ndarray, world: World, px, scale: float) -> None:
    """The goal region, walls, boxes and ball, top-down; `px` maps inches to pixels."""
    if world.goal is not None:
        g = world.goal
        cv2.rectangle(image, px(g.x_min, g.y_max), px(g.x_max, g.y_min), (200, 240, 200), -1)
    for wall in world.walls:
        cv2.line(image, px(wall.x1, wall.y1), px(wall.x2, wall.y2), (40, 40, 40), max(2, int(world.wall_thickness * scale)))
    for box in world.boxes:
        cv2.rectangle(image, px(box.x, box.y + box.height), px(box.x + box.width, box.y), (90, 90, 90), -1)
    if world.ball is not None:
        cv2.circle(image, px(world.ball.x, world.ball.y), max(3, int(world.ball.radius * scale)), world.ball.color, -1)


def plot_run(world: World, path, starts, summary: dict, title: str) -> np.ndarray:
    bounds = world.bounds()
    xs = [p[0] for p in path] + [bounds.x_min, bounds.x_max]
    ys = [p[1] for p in path] + [bounds.y_min, bounds.y_max]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    width = int((x1 - x0) * SCALE) + 2 * MARGIN
    height = int((y1 - y0) * SCALE) + 2 * MARGIN + 40
    image = np.full((height, width, 3), 255, dtype=np.uint8)

    def px(x: float, y: float) -> tuple[int, int]:
        return int(MARGIN + (x - x0) * SCALE), int(height - MARGIN - (y - y0) * SCALE)

    draw_world(image, world, px, SCALE)
    points = np.array([px(x, y) for x, y in path], dtype=np.int32)
    if len(points) > 1:
        cv2.polylines(image, [points], False, (200, 80, 20), 2, cv2.LINE_AA)
    sx, sy = px(world.start.x, world.start.y)
    heading = math.radians(world.start.heading)
    cv2.arrowedLine(image, (sx, sy), (int(sx + 25 * math.cos(heading)), int(sy - 25 * math.sin(heading))),
                    (20, 140, 20), 2, tipLength=0.35)
    marked: dict[int, list[tuple[float, float]]] = {}
    labelled: list[tuple[int, int]] = []
    for inst, x, y in starts:
        # a loop starts its instructions on every pass: mark each one again only after it moved on
        if any(math.dist((x, y), q) < MARK_SPACING for q in marked.get(inst, [])):
            continue
        marked.setdefault(inst, []).append((x, y))
        p = px(x, y)
        cv2.circle(image, p, 3, (30, 30, 200), -1)
        if all(abs(p[0] - q[0]) + abs(p[1] - q[1]) > 14 for q in labelled):
            cv2.putText(image, str(inst), (p[0] + 4, p[1] - 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (30, 30, 200), 1, cv2.LINE_AA)
            labelled.append(p)
    ex, ey = path[-1]
    cv2.circle(image, px(ex, ey), 6, (200, 80, 20), 2)
    text = f"{title}  |  {world.name}  |  {summary['outcome']}  |  {summary['sim_time_s']:.1f} s  |  seed {summary['seed']}"
    cv2.putText(image, text, (10, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    return image


def encode_png(image: np.ndarray) -> bytes:
    ok, data = cv2.imencode(".png", image)
    if not ok:  # cannot happen for an 8-bit BGR image; say so rather than write nothing
        raise ValueError("OpenCV could not encode the plot as PNG")
    return data.tobytes()
