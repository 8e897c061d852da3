"""The pan head's camera (a raycast first-person view) and the ball-tracking vision (OpenCV).

The tracker decides "the camera sees the orange ball" from the image alone: an HSV colour
threshold and contours, as the thesis's ball-tracking node does with OpenCV.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from nlgraph.sim.rays import RayCaster

WIDTH, HEIGHT = 160, 120
FOV_DEGREES = 60.0
FOCAL = (WIDTH / 2) / math.tan(math.radians(FOV_DEGREES) / 2)
CAMERA_HEIGHT = 6.0  # inches above the floor
WALL_HEIGHT = 12.0
VIEW_RANGE = 400.0
ORANGE_LOW = np.array([5, 150, 150], dtype=np.uint8)
ORANGE_HIGH = np.array([25, 255, 255], dtype=np.uint8)
MIN_BALL_AREA = 6.0  # pixels


def _background() -> np.ndarray:
    frame = np.empty((HEIGHT, WIDTH, 3), dtype=np.uint8)
    frame[: HEIGHT // 2] = (210, 200, 190)
    frame[HEIGHT // 2 :] = (90, 90, 90)
    frame.flags.writeable = False  # shared by every frame: copied, never changed
    return frame


BACKGROUND = _background()


def background() -> np.ndarray:
    """Sky and floor, nothing else: a new frame to draw on."""
    return BACKGROUND.copy()


def ball_in_view(ball, x: float, y: float, angle: float) -> bool:
    """Whether the ball lies inside the camera's field of view and range (it may still be hidden
    behind a wall; only the rendered image tells). Frames without it need no walls drawn: walls
    have no orange, so the tracker's answer is the same."""
    if ball is None:
        return False
    dx, dy = ball.x - x, ball.y - y
    distance = math.hypot(dx, dy)
    if distance > VIEW_RANGE:
        return False
    bearing = abs((math.degrees(math.atan2(dy, dx) - angle) + 180.0) % 360.0 - 180.0)
    spread = math.degrees(math.asin(min(1.0, ball.radius / max(distance, ball.radius))))
    return bearing <= FOV_DEGREES / 2 + spread + 1.0


COLUMN_ANGLES = np.arctan((WIDTH / 2 - np.arange(WIDTH) - 0.5) / FOCAL)
ROWS = np.arange(HEIGHT)[:, None]


def render(caster: RayCaster, ball, x: float, y: float, angle: float) -> np.ndarray:
    """A BGR frame seen from (x, y) looking along `angle` (radians): one ray per column."""
    horizon = HEIGHT / 2
    rays = angle + COLUMN_ANGLES
    distance, on_ball = caster.cast(x, y, rays, VIEW_RANGE)
    seen = distance < VIEW_RANGE
    depth = np.maximum(0.5, distance * np.cos(COLUMN_ANGLES))
    top = horizon - FOCAL * (WALL_HEIGHT - CAMERA_HEIGHT) / depth
    bottom = horizon + FOCAL * CAMERA_HEIGHT / depth
    shade = np.maximum(60, 230 - depth * 0.6).astype(np.uint8)
    colors = np.repeat(shade[:, None], 3, axis=1)
    if ball is not None and on_ball.any():
        dx, dy = ball.x - x, ball.y - y
        offset = np.abs(-np.sin(rays) * dx + np.cos(rays) * dy)
        half = np.sqrt(np.maximum(0.0, ball.radius ** 2 - offset ** 2))
        centre = horizon + FOCAL * (CAMERA_HEIGHT - ball.radius) / depth
        top = np.where(on_ball, centre - FOCAL * half / depth, top)
        bottom = np.where(on_ball, centre + FOCAL * half / depth, bottom)
        colors[on_ball] = ball.color
    mask = seen[None, :] & (ROWS >= np.floor(top)[None, :]) & (ROWS < np.ceil(bottom)[None, :])
    return np.where(mask[:, :, None], colors[None, :, :], BACKGROUND)


def _orange(frame: np.ndarray) -> np.ndarray:
    return cv2.inRange(cv2.cvtColor(frame, cv2.COLOR_BGR2HSV), ORANGE_LOW, ORANGE_HIGH)


def ball_box(frame: np.ndarray) -> tuple[int, int, int, int]:
    """(x, y, width, height) in pixels around every orange pixel of a frame in which the tracker
    sees the ball: what a recording draws on its camera frames."""
    x, y, w, h = cv2.boundingRect(_orange(frame))
    return int(x), int(y), int(w), int(h)


def track_ball(frame: np.ndarray) -> tuple[bool, float | None, float]:
    """(seen, horizontal centre in pixels, area) of the largest orange blob."""
    mask = _orange(frame)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return False, None, 0.0
    largest = max(contours, key=cv2.contourArea)
    area = max(cv2.contourArea(largest), float(cv2.countNonZero(mask)))
    if area < MIN_BALL_AREA:
        return False, None, area
    moments = cv2.moments(largest)
    cx = moments["m10"] / moments["m00"] if moments["m00"] else float(largest[0][0][0])
    return True, cx, area
