"""Worlds nobody shaped for a mission: seeded perfect mazes, rooms with random boxes, and variants
of the thesis's worlds (corridors scaled, walls jittered). Pure: parameters and a seed in, world
data (the YAML format of nlgraph/sim/worlds/) out.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np
import yaml

from nlgraph.sim.world import COLORS, World, parse_world


def _rounded(value: float) -> float:
    return round(float(value), 2)


def maze(columns: int, rows: int, corridor: float, seed: int, wall_thickness: float = 1.0,
         widest: float | None = None) -> dict:
    """A perfect maze (one route between any two cells; randomised depth-first search) of
    `columns` x `rows` cells `corridor` inches wide, or, with `widest`, each column and each row of
    cells its own width from `corridor` to `widest` (corridors of several widths in one maze; the
    same maze as with one width, for the seed). The rover starts in cell (0, 0) facing its only
    opening; the ball is at the dead end farthest from it (by route), and the goal is that cell."""
    rng = np.random.default_rng(seed)
    open_east = np.zeros((columns, rows), dtype=bool)
    open_north = np.zeros((columns, rows), dtype=bool)
    visited = np.zeros((columns, rows), dtype=bool)
    stack = [(0, 0)]
    visited[0, 0] = True
    while stack:
        cx, cy = stack[-1]
        options = [(nx, ny) for nx, ny in ((cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1))
                   if 0 <= nx < columns and 0 <= ny < rows and not visited[nx, ny]]
        if not options:
            stack.pop()
            continue
        nx, ny = options[int(rng.integers(len(options)))]
        if nx != cx:
            open_east[min(cx, nx), cy] = True
        else:
            open_north[cx, min(cy, ny)] = True
        visited[nx, ny] = True
        stack.append((nx, ny))

    def neighbours(x: int, y: int):
        if x + 1 < columns and open_east[x, y]:
            yield x + 1, y
        if x > 0 and open_east[x - 1, y]:
            yield x - 1, y
        if y + 1 < rows and open_north[x, y]:
            yield x, y + 1
        if y > 0 and open_north[x, y - 1]:
            yield x, y - 1

    distance = {(0, 0): 0}
    queue = deque([(0, 0)])
    while queue:
        cell = queue.popleft()
        for other in neighbours(*cell):
            if other not in distance:
                distance[other] = distance[cell] + 1
                queue.append(other)
    dead_ends = [c for c in distance if c != (0, 0) and len(list(neighbours(*c))) == 1]
    ball_cell = max(dead_ends, key=lambda c: (distance[c], c))

    xs = _edges(columns, corridor, widest, rng)  # where each column and row of cells begins
    ys = _edges(rows, corridor, widest, rng)
    walls = [[0, 0, xs[-1], 0], [0, 0, 0, ys[-1]], [xs[-1], 0, xs[-1], ys[-1]], [0, ys[-1], xs[-1], ys[-1]]]
    for x in range(columns):
        for y in range(rows):
            if x + 1 < columns and not open_east[x, y]:
                walls.append([xs[x + 1], ys[y], xs[x + 1], ys[y + 1]])
            if y + 1 < rows and not open_north[x, y]:
                walls.append([xs[x], ys[y + 1], xs[x + 1], ys[y + 1]])
    first = next(neighbours(0, 0))
    heading = 0.0 if first[0] == 1 else 90.0
    bx, by = ball_cell
    widths = f"{corridor:g}" if widest is None else f"{corridor:g}-{widest:g}"
    return {
        "name": f"maze_{columns}x{rows}_c{widths}_s{seed}",
        "description": f"A generated perfect maze of {columns} x {rows} cells, corridors {widths} in wide "
                       f"(seed {seed}); the ball is at the dead end farthest from the start, {distance[ball_cell]} "
                       "cells along the route; the goal is its cell.",
        "wall_thickness": wall_thickness,
        "walls": [[_rounded(v) for v in w] for w in _merged(walls)],
        "ball": {"x": _rounded((xs[bx] + xs[bx + 1]) / 2), "y": _rounded((ys[by] + ys[by + 1]) / 2), "radius": 4,
                 "color": "orange"},
        "start": {"x": _rounded(xs[1] / 2), "y": _rounded(ys[1] / 2), "heading": heading},
        "goal": {"x_min": _rounded(xs[bx]), "y_min": _rounded(ys[by]), "x_max": _rounded(xs[bx + 1]),
                 "y_max": _rounded(ys[by + 1])},
    }


def _edges(cells: int, corridor: float, widest: float | None, rng: np.random.Generator) -> list[float]:
    """The coordinates where `cells` cells side by side begin and the last one ends."""
    widths = [corridor] * cells if widest is None else [float(w) for w in rng.uniform(corridor, widest, cells)]
    return [float(v) for v in np.concatenate(([0.0], np.cumsum(widths)))]


def _merged(walls: list[list[float]]) -> list[list[float]]:
    """Collinear walls that touch joined into one (fewer segments for the sensors to test)."""
    horizontal: dict[float, list[tuple[float, float]]] = {}
    vertical: dict[float, list[tuple[float, float]]] = {}
    for x1, y1, x2, y2 in walls:
        if y1 == y2:
            horizontal.setdefault(y1, []).append((min(x1, x2), max(x1, x2)))
        else:
            vertical.setdefault(x1, []).append((min(y1, y2), max(y1, y2)))
    out = []
    for lines, make in ((horizontal, lambda k, a, b: [a, k, b, k]), (vertical, lambda k, a, b: [k, a, k, b])):
        for key, spans in sorted(lines.items()):
            spans.sort()
            start, end = spans[0]
            for a, b in spans[1:]:
                if a <= end:
                    end = max(end, b)
                else:
                    out.append(make(key, start, end))
                    start, end = a, b
            out.append(make(key, start, end))
    return out


def room(width: float, height: float, boxes: int, seed: int) -> dict:
    """A walled room with `boxes` random boxes that do not overlap each other, the rover's start
    (the middle of the south side, facing north) or the ball (somewhere north, in the clear)."""
    rng = np.random.default_rng(seed)
    start = (width / 2, 20.0)
    placed: list[tuple[float, float, float, float]] = []

    def clear(x, y, w, h, margin):
        return all(x + w + margin <= bx or bx + bw + margin <= x or y + h + margin <= by or by + bh + margin <= y
                   for bx, by, bw, bh in placed)

    ball = None
    for _ in range(200):
        candidate = (float(rng.uniform(20, width - 20)), float(rng.uniform(height * 0.6, height - 20)))
        if math.dist(candidate, start) > height / 3:
            ball = candidate
            break
    ball = ball or (width / 2, height - 24)
    attempts = 0
    while len(placed) < boxes and attempts < 1000:
        attempts += 1
        w, h = float(rng.uniform(12, 48)), float(rng.uniform(12, 48))
        x, y = float(rng.uniform(10, width - w - 10)), float(rng.uniform(40, height - h - 10))
        near_start = not (x + w + 24 <= start[0] - 12 or start[0] + 12 <= x - 24 or y >= start[1] + 36)
        near_ball = not (x + w + 16 <= ball[0] or ball[0] + 16 <= x or y + h + 16 <= ball[1] or ball[1] + 16 <= y)
        if not near_start and not near_ball and clear(x, y, w, h, 30):
            placed.append((x, y, w, h))
    return {
        "name": f"room_{width:g}x{height:g}_b{boxes}_s{seed}",
        "description": f"A generated room of {width:g} x {height:g} in with {len(placed)} random boxes (seed {seed}); "
                       "the goal is the area around the ball.",
        "walls": [[0, 0, width, 0], [width, 0, width, height], [width, height, 0, height], [0, height, 0, 0]],
        "boxes": [{"x": _rounded(x), "y": _rounded(y), "width": _rounded(w), "height": _rounded(h)} for x, y, w, h in placed],
        "ball": {"x": _rounded(ball[0]), "y": _rounded(ball[1]), "radius": 4, "color": "orange"},
        "start": {"x": _rounded(start[0]), "y": _rounded(start[1]), "heading": 90.0},
        "goal": {"x_min": _rounded(max(0, ball[0] - 36)), "y_min": _rounded(max(0, ball[1] - 36)),
                 "x_max": _rounded(min(width, ball[0] + 36)), "y_max": _rounded(min(height, ball[1] + 36))},
    }


def variant(world: World, scale: float = 1.0, jitter: float = 0.0, seed: int = 0) -> dict:
    """A thesis world with its corridors scaled by `scale` (about the start, so the rover keeps its
    place against the first wall) and every wall end moved by up to `jitter` inches (seeded)."""
    rng = np.random.default_rng(seed)
    ox, oy = world.start.x, world.start.y

    def point(x: float, y: float, wobble: bool) -> tuple[float, float]:
        px, py = ox + (x - ox) * scale, oy + (y - oy) * scale
        if wobble and jitter:
            px += float(rng.uniform(-jitter, jitter))
            py += float(rng.uniform(-jitter, jitter))
        return _rounded(px), _rounded(py)

    ends: dict[tuple[float, float], tuple[float, float]] = {}  # a corner shared by walls moves once

    def moved(x: float, y: float) -> tuple[float, float]:
        if (x, y) not in ends:
            ends[(x, y)] = point(x, y, True)
        return ends[(x, y)]

    data: dict = {
        "name": f"{world.name}_x{scale:g}_j{jitter:g}_s{seed}",
        "description": f"{world.name} with corridors scaled by {scale:g} and wall ends jittered by up to "
                       f"{jitter:g} in (seed {seed}).",
        "wall_thickness": world.wall_thickness,
        "walls": [[*moved(w.x1, w.y1), *moved(w.x2, w.y2)] for w in world.walls],
        "start": {"x": ox, "y": oy, "heading": world.start.heading},
    }
    if world.boxes:
        data["boxes"] = []
        for b in world.boxes:
            x, y = point(b.x, b.y, False)
            data["boxes"].append({"x": x, "y": y, "width": _rounded(b.width * scale), "height": _rounded(b.height * scale)})
    if world.ball is not None:
        x, y = point(world.ball.x, world.ball.y, False)
        colour = next((k for k, v in COLORS.items() if v == world.ball.color), "orange")
        data["ball"] = {"x": x, "y": y, "radius": world.ball.radius, "color": colour}
    if world.goal is not None:
        x1, y1 = point(world.goal.x_min, world.goal.y_min, False)
        x2, y2 = point(world.goal.x_max, world.goal.y_max, False)
        data["goal"] = {"x_min": min(x1, x2), "y_min": min(y1, y2), "x_max": max(x1, x2), "y_max": max(y1, y2)}
    if world.turning_radius:  # the rover it was drawn for drives its variants too
        data["rover"] = {"turning_radius": world.turning_radius}
    return data



def to_yaml(data: dict) -> str:
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)


def to_world(data: dict) -> World:
    """The world the data describes, validated as a world file is."""
    return parse_world(to_yaml(data), f"{data.get('name', 'generated')}.yaml")
