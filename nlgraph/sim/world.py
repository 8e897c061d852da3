"""World files (YAML, inches and degrees): walls, boxes, the ball, the rover's start and a goal.

Built-in worlds ship as package data (nlgraph/sim/worlds/); a user's world works by path.
Errors name the file and the line of the offending entry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TypeGuard

import yaml

from nlgraph.diagnostics import CompileError, Span, fail
from nlgraph.vocabulary import MAX_TURNING_RADIUS
from nlgraph.yamlfile import (KEY_LINES, LINE, YAMLFileError, error_line, item_line, load_with_lines, read_data_file,
                              unknown_key)


@dataclass(frozen=True, slots=True)
class Segment:
    x1: float
    y1: float
    x2: float
    y2: float


@dataclass(frozen=True, slots=True)
class Box:
    x: float  # lower-left corner
    y: float
    width: float
    height: float


@dataclass(frozen=True, slots=True)
class Ball:
    x: float
    y: float
    radius: float
    color: tuple[int, int, int]  # BGR, as OpenCV draws


@dataclass(frozen=True, slots=True)
class Region:
    x_min: float
    y_min: float
    x_max: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max


@dataclass(frozen=True, slots=True)
class Pose:
    x: float
    y: float
    heading: float  # degrees, counter-clockwise from +x


@dataclass(frozen=True, slots=True)
class World:
    name: str
    description: str
    walls: tuple[Segment, ...]
    boxes: tuple[Box, ...]
    ball: Ball | None
    start: Pose
    goal: Region | None
    wall_thickness: float = 1.0
    # the rover the world was drawn for, when it turns in arcs (its `rover: {turning_radius: N}`):
    # what `nlgraph run` drives there unless the option or the mission says otherwise
    turning_radius: float | None = None

    def bounds(self) -> Region:
        xs, ys = [], []
        for w in self.walls:
            xs += [w.x1, w.x2]
            ys += [w.y1, w.y2]
        for b in self.boxes:
            xs += [b.x, b.x + b.width]
            ys += [b.y, b.y + b.height]
        xs.append(self.start.x)
        ys.append(self.start.y)
        return Region(min(xs), min(ys), max(xs), max(ys))


def time_allowed(world: World) -> float:
    """The simulated seconds a run gets unless told: 300, or more in a large world. A wall
    follower drives along each wall about once, at about 8 in/s with its turns; a quarter second
    per inch of wall (and of box side) gives it that twice over (a 7 x 6 maze of 60-in corridors:
    840 s). At most an hour: a world drawn miles wide should not run for days by default."""
    walls = sum(math.dist((w.x1, w.y1), (w.x2, w.y2)) for w in world.walls)
    sides = sum(2 * (b.width + b.height) for b in world.boxes)
    return min(3600.0, max(300.0, round((walls + sides) / 4)))


COLORS = {"orange": (0, 140, 255), "red": (40, 40, 220), "green": (60, 200, 60), "blue": (220, 120, 40),
          "yellow": (40, 220, 240)}


MAX_COORDINATE = 100_000.0  # inches (about 2.5 km): any world a rover mission needs
MAX_WALLS = 100_000
MAX_THICKNESS = 24.0


def _finite(value: object) -> TypeGuard[int | float]:
    """A number a world can use: finite and within MAX_COORDINATE (a 400-digit integer is not)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value)) and abs(float(value)) <= MAX_COORDINATE
    except OverflowError:
        return False


def _shown(value) -> str:
    """A value as an error quotes it: never more than a short window of it."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "…"


def _problem(path: str, line: int, message: str, help: str) -> CompileError:
    return CompileError([fail("E010", message, Span(0, 0, line, 1, line, 1), help, file=path)])


def _line(item: dict, default: int, key: str | None = None) -> int:
    """The line of a mapping (or of one of its keys) as the YAML loader recorded it."""
    value = item.get(KEY_LINES, {}).get(key) if key else item.get(LINE)
    return value if isinstance(value, int) else default


def _only_known(item: dict, known: tuple[str, ...], what: str, path: str, line: int) -> None:
    """`bal:` for `ball:` would leave the world without its ball, `headng:` the rover facing north."""
    found = unknown_key(item, known)
    if found:
        key, hint = found
        raise _problem(path, _line(item, line, str(key)), f"unknown key {_shown(key)} in {what}{hint}",
                       f"{what} has " + ", ".join(f"`{k}`" for k in known))


def _number(data: dict, key: str, path: str, line: int, positive: bool = False) -> float:
    value = data.get(key)
    line = _line(data, line, key)
    if not _finite(value):
        raise _problem(path, line, f"`{key}` must be a finite number (inches or degrees) of at most "
                       f"{MAX_COORDINATE:g}, got {_shown(value)}", f"write e.g. `{key}: 24`")
    if positive and value <= 0:
        raise _problem(path, line, f"`{key}` must be greater than zero", f"write e.g. `{key}: 4`")
    return float(value)


def parse_world(text: str, path: str) -> World:
    try:
        data = load_with_lines(text)
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc)
        raise _problem(path, error_line(exc), f"not a world file nlgraph can read: {_shown(problem)[1:-1]}",
                       "check the indentation and brackets of this line (YAML, no aliases)") from None
    if not isinstance(data, dict):
        raise _problem(path, 1, "a world file is a mapping with `walls`, `start`, …", "see docs/sim.md, section Worlds")
    top = _line(data, 1)
    _only_known(data, ("name", "description", "walls", "boxes", "ball", "start", "goal", "wall_thickness", "rover"),
                "a world file", path, top)
    for key in ("walls", "boxes"):
        if not isinstance(data.get(key) or [], list):
            raise _problem(path, _line(data, top, key), f"`{key}` must be a list", f"write `{key}:` and one `- …` line per item")
    walls = []
    if len(data.get("walls") or []) > MAX_WALLS:
        raise _problem(path, _line(data, top, "walls"), f"more than {MAX_WALLS} walls", "join walls that touch into longer ones")
    for k, item in enumerate(data.get("walls") or []):
        line = item_line(data["walls"], k, _line(data, top, "walls"))
        if not (isinstance(item, list) and len(item) == 4 and all(_finite(v) for v in item)):
            raise _problem(path, line, f"each wall is `[x1, y1, x2, y2]`: four finite numbers of "
                           f"inches, at most {MAX_COORDINATE:g}; got {_shown(item)}", "write e.g. `- [0, 0, 0, 120]`")
        segment = Segment(*map(float, item))
        if (segment.x1, segment.y1) == (segment.x2, segment.y2):
            raise _problem(path, line, f"the wall {_shown(item)} has no length",
                           "give its two different ends")
        walls.append(segment)
    boxes = []
    for k, item in enumerate(data.get("boxes") or []):
        if not isinstance(item, dict):
            raise _problem(path, item_line(data["boxes"], k, top), "each box is `{x, y, width, height}`", "write e.g. `- {x: 90, y: 100, width: 60, height: 40}`")
        line = _line(item, top)
        _only_known(item, ("x", "y", "width", "height"), "a box", path, line)
        boxes.append(Box(_number(item, "x", path, line), _number(item, "y", path, line),
                         _number(item, "width", path, line, True), _number(item, "height", path, line, True)))
    ball = None
    if data.get("ball") is not None:
        item = data["ball"]
        if not isinstance(item, dict):
            raise _problem(path, top, "`ball` is `{x, y, radius, color}`", "write e.g. `ball: {x: 0, y: 60, radius: 4}`")
        line = _line(item, top)
        _only_known(item, ("x", "y", "radius", "color"), "the ball", path, line)
        color = item.get("color", "orange")
        if not isinstance(color, str) or color not in COLORS:
            raise _problem(path, line, f"unknown ball colour {_shown(color)}", "use one of: " + ", ".join(COLORS))
        ball = Ball(_number(item, "x", path, line), _number(item, "y", path, line),
                    _number(item, "radius", path, line, True) if "radius" in item else 4.0, COLORS[color])
    start = data.get("start")
    if not isinstance(start, dict):
        raise _problem(path, top, "the world needs a `start: {x, y, heading}` for the rover",
                       "write e.g. `start: {x: 24, y: 20, heading: 90}`")
    line = _line(start, top)
    _only_known(start, ("x", "y", "heading"), "the start", path, line)
    pose = Pose(_number(start, "x", path, line), _number(start, "y", path, line),
                _number(start, "heading", path, line) if "heading" in start else 90.0)
    goal = None
    if data.get("goal") is not None:
        item = data["goal"]
        line = _line(item, top) if isinstance(item, dict) else top
        if not isinstance(item, dict):
            raise _problem(path, line, "`goal` is `{x_min, y_min, x_max, y_max}`", "write the goal region's corners")
        _only_known(item, ("x_min", "y_min", "x_max", "y_max"), "the goal", path, line)
        goal = Region(*(_number(item, k, path, line) for k in ("x_min", "y_min", "x_max", "y_max")))
        if goal.x_min >= goal.x_max or goal.y_min >= goal.y_max:
            raise _problem(path, line, "the goal region is empty (min ≥ max)", "swap the corners")
    if not walls and not boxes:
        raise _problem(path, top, "the world has no walls or boxes", "add `walls:` (segments in inches)")
    thickness = _number(data, "wall_thickness", path, top, positive=True) if "wall_thickness" in data else 1.0
    if thickness > MAX_THICKNESS:
        raise _problem(path, _line(data, top, "wall_thickness"), f"`wall_thickness` must be at most {MAX_THICKNESS:g} inches",
                       "write e.g. `wall_thickness: 1`")
    if ball is not None and ball.radius > 100:
        raise _problem(path, _line(data, top, "ball"), "the ball's radius must be at most 100 inches", "write e.g. `radius: 4`")
    turning_radius = _rover(data, path, top)
    _check_start(pose, walls, boxes, thickness, path, _line(start, top))
    if ball is not None:
        _check_ball(ball, pose, walls, boxes, thickness, path, _line(data["ball"], top))
    return World(str(data.get("name") or Path(path).stem), str(data.get("description", "")).strip(),
                 tuple(walls), tuple(boxes), ball, pose, goal, thickness, turning_radius)


def _rover(data: dict, path: str, top: int) -> float | None:
    """`rover: {turning_radius: 10}`: the world was drawn for a rover whose turns are arcs of that
    radius (the thesis's car, section 5.2); 0 or no line, one that turns in place."""
    if data.get("rover") is None:
        return None
    item = data["rover"]
    line = _line(item, top) if isinstance(item, dict) else _line(data, top, "rover")
    if not isinstance(item, dict):
        raise _problem(path, line, "`rover` is `{turning_radius: N}`", "write e.g. `rover: {turning_radius: 10}`")
    _only_known(item, ("turning_radius",), "the rover", path, line)
    radius = item.get("turning_radius")
    if not _finite(radius) or not 0 <= radius <= MAX_TURNING_RADIUS:
        raise _problem(path, _line(item, line, "turning_radius"), f"`turning_radius` must be a number of inches from 0 "
                       f"(turns in place) to {MAX_TURNING_RADIUS:g}, got {_shown(radius)}",
                       "write e.g. `turning_radius: 10` (the thesis's car)")
    return float(radius) or None


ROVER_LENGTH, ROVER_WIDTH = 10.0, 7.0  # inches: the rover's footprint (physics.RoverSpec takes its size from here)
START_CLEARANCE = ROVER_WIDTH / 2  # half the rover's width must fit between its centre and any wall


def _overlapped(x: float, y: float, clearance: float, walls, boxes, thickness: float) -> str | None:
    """The wall or box a disc of radius `clearance` at (x, y) is inside or against, if any."""
    for w in walls:
        dx, dy = w.x2 - w.x1, w.y2 - w.y1
        t = max(0.0, min(1.0, ((x - w.x1) * dx + (y - w.y1) * dy) / (dx * dx + dy * dy)))
        if math.hypot(x - (w.x1 + t * dx), y - (w.y1 + t * dy)) < thickness / 2 + clearance:
            return f"the wall [{w.x1:g}, {w.y1:g}, {w.x2:g}, {w.y2:g}]"
    for b in boxes:
        if b.x - clearance < x < b.x + b.width + clearance and b.y - clearance < y < b.y + b.height + clearance:
            return "a box"
    return None


def _check_start(pose: Pose, walls, boxes, thickness: float, path: str, line: int) -> None:
    """The rover must not start inside (or touching) a wall or a box. (A world need not be closed:
    one wall in open space is a world too, so the start may lie outside the walls' extent.)"""
    hit = _overlapped(pose.x, pose.y, START_CLEARANCE, walls, boxes, thickness)
    if hit:
        raise _problem(path, line, f"the start ({pose.x:g}, {pose.y:g}) is inside or against {hit}",
                       "move the start away from " + ("the box" if hit == "a box" else "the wall"))


def _check_ball(ball: Ball, start: Pose, walls, boxes, thickness: float, path: str, line: int) -> None:
    """The ball must lie clear of the walls and boxes: one half inside a wall would be seen by the
    camera as half a ball, and reached where no rover can go."""
    hit = _overlapped(ball.x, ball.y, ball.radius, walls, boxes, thickness)
    if hit:
        raise _problem(path, line, f"the ball at ({ball.x:g}, {ball.y:g}) (radius {ball.radius:g} in) is inside or "
                       f"against {hit}", "move the ball into open floor, at least its radius from every wall")
    if _under_the_rover(ball, start):
        raise _problem(path, line, f"the ball at ({ball.x:g}, {ball.y:g}) (radius {ball.radius:g} in) touches the "
                       f"rover at its start ({start.x:g}, {start.y:g}): the run would begin with a collision",
                       "move the ball or the start: the rover is a 10 x 7 in box centred on the start")


def _under_the_rover(ball: Ball, start: Pose) -> bool:
    """Whether the ball overlaps the rover's footprint (a 10 x 7 in box turned to the start's heading)."""
    heading = math.radians(start.heading)
    dx, dy = ball.x - start.x, ball.y - start.y
    along = dx * math.cos(heading) + dy * math.sin(heading)
    across = -dx * math.sin(heading) + dy * math.cos(heading)
    nearest_along = max(-ROVER_LENGTH / 2, min(ROVER_LENGTH / 2, along))
    nearest_across = max(-ROVER_WIDTH / 2, min(ROVER_WIDTH / 2, across))
    return math.hypot(along - nearest_along, across - nearest_across) < ball.radius


def builtin_worlds() -> list[str]:
    folder = resources.files("nlgraph.sim.worlds")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_world(name_or_path: str) -> World:
    """A built-in world by name, or a world file by path. Raises CompileError (located) or OSError."""
    if name_or_path in builtin_worlds():
        text = resources.files("nlgraph.sim.worlds").joinpath(name_or_path + ".yaml").read_text(encoding="utf-8")
        return parse_world(text, f"{name_or_path}.yaml")
    path = Path(name_or_path)
    if not path.exists():
        known = ", ".join(builtin_worlds())
        raise CompileError([fail("E011", f"no world named `{name_or_path}`", Span(0, 0),
                                 f"use a built-in world ({known}) or the path of a world file", file=name_or_path)])
    try:
        text = read_data_file(path)
    except YAMLFileError as exc:
        raise _problem(str(path), 1, str(exc), "give a world file (YAML) of a sensible size") from None
    return parse_world(text, str(path))
