"""A run's timeline as a video (`nlgraph run --video run.mp4`, `--gif`, `nlgraph replay`): a
top-down view that follows the rover, the pan camera's view as an inset, the running sentence
highlighted in a caption, and the sim time. Frames are taken at a fixed rate of sim time, so a
40 s run is a 40 s video unless `speed` says otherwise. H.264 MP4 (browsers play it) or GIF, by
the ffmpeg that imageio-ffmpeg ships."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from nlgraph.sim.physics import RoverSpec
from nlgraph.sim.plot import draw_world
from nlgraph.sim.recording import Timeline
from nlgraph.sim.world import World

WIDTH, HEIGHT = 640, 480
SCALE = 2.0  # pixels per inch in the top-down view
INSET = 1.5  # the camera inset, times the camera's 160 x 120
CAPTION = 56  # pixels of caption under the view
MARGIN = 40  # inches of floor drawn around the world
EXTRA = "install the recording extra: pip install 'nlgraph[record]'"


def _canvas(world: World) -> tuple[np.ndarray, tuple[float, float, float]]:
    """The whole world drawn once, and (x0, y1, scale) to map inches to its pixels."""
    b = world.bounds()
    x0, y0, x1, y1 = b.x_min - MARGIN, b.y_min - MARGIN, b.x_max + MARGIN, b.y_max + MARGIN
    image = np.full((int((y1 - y0) * SCALE) + 1, int((x1 - x0) * SCALE) + 1, 3), 245, dtype=np.uint8)

    def px(x: float, y: float) -> tuple[int, int]:
        return int(round((x - x0) * SCALE)), int(round((y1 - y) * SCALE))

    draw_world(image, world, px, SCALE)
    return image, (x0, y1, SCALE)


def _latest(items: list, t: float, key=lambda item: item[0]):
    """The last of time-ordered items at or before t (binary search), or None."""
    lo, hi = 0, len(items)
    while lo < hi:
        mid = (lo + hi) // 2
        if key(items[mid]) <= t:
            lo = mid + 1
        else:
            hi = mid
    return items[lo - 1] if lo else None


def frames(timeline: Timeline, fps: float = 10.0, speed: float = 1.0) -> Iterator[np.ndarray]:
    """The video's frames (BGR, WIDTH x HEIGHT + CAPTION) of the run, every 1/fps s of video."""
    canvas, (x0, y1, scale) = _canvas(timeline.world)
    spec = RoverSpec()
    end = timeline.poses[-1][0] if timeline.poses else 0.0
    count = max(1, int(math.floor(end / speed * fps)) + 1)
    drawn = 0  # poses already drawn into the canvas as the path

    def px(x: float, y: float) -> tuple[float, float]:
        return (x - x0) * scale, (y1 - y) * scale

    for k in range(count):
        t = min(end, k * speed / fps)
        while drawn + 1 < len(timeline.poses) and timeline.poses[drawn + 1][0] <= t:
            before, after = timeline.poses[drawn], timeline.poses[drawn + 1]
            cv2.line(canvas, tuple(map(int, px(before[1], before[2]))), tuple(map(int, px(after[1], after[2]))),
                     (200, 80, 20), 2, cv2.LINE_AA)
            drawn += 1
        pose = _latest(timeline.poses, t) or (0.0, timeline.world.start.x, timeline.world.start.y,
                                                timeline.world.start.heading)
        _, x, y, heading = pose
        cx, cy = px(x, y)
        view = np.full((HEIGHT + CAPTION, WIDTH, 3), 245, dtype=np.uint8)
        left, top = int(cx - WIDTH / 2), int(cy - HEIGHT / 2)
        sx0, sy0 = max(0, left), max(0, top)
        sx1, sy1 = min(canvas.shape[1], left + WIDTH), min(canvas.shape[0], top + HEIGHT)
        if sx1 > sx0 and sy1 > sy0:
            view[sy0 - top:sy1 - top, sx0 - left:sx1 - left] = canvas[sy0:sy1, sx0:sx1]
        centre = np.array([WIDTH / 2, HEIGHT / 2])
        a = math.radians(heading)
        forward, side = np.array([math.cos(a), -math.sin(a)]), np.array([math.sin(a), math.cos(a)])
        half_l, half_w = spec.length / 2 * scale, spec.width / 2 * scale
        corners = [centre + u * half_l * forward + v * half_w * side for u, v in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
        cv2.fillPoly(view[:HEIGHT], [np.array(corners, dtype=np.int32)], (60, 120, 220), cv2.LINE_AA)
        pan_sample = _latest(timeline.pan, t)
        p = math.radians(heading + (pan_sample[1] if pan_sample else 0.0))
        head = centre + spec.pan_offset * scale * forward
        tip = head + 24 * np.array([math.cos(p), -math.sin(p)])
        cv2.arrowedLine(view, tuple(head.astype(int)), tuple(tip.astype(int)), (20, 20, 200), 2, cv2.LINE_AA, tipLength=0.3)
        shot = _latest(timeline.frames, t, key=lambda f: f.t)
        if shot is not None:
            image = cv2.imdecode(np.frombuffer(shot.jpeg, np.uint8), cv2.IMREAD_COLOR)
            assert image is not None, "a recorded frame is a JPEG the recorder encoded"
            inset = cv2.resize(image, (int(image.shape[1] * INSET), int(image.shape[0] * INSET)),
                               interpolation=cv2.INTER_NEAREST)
            h, w = inset.shape[:2]
            view[8:8 + h, WIDTH - 8 - w:WIDTH - 8] = inset
            cv2.rectangle(view, (WIDTH - 9 - w, 7), (WIDTH - 8, 8 + h), (0, 0, 0), 1)
        cv2.putText(view, f"t = {t:5.1f} s", (10, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 1, cv2.LINE_AA)
        running = _latest(timeline.running, t, key=lambda r: r.t)  # thousands of changes: search, not scan
        cv2.rectangle(view, (0, HEIGHT), (WIDTH, HEIGHT + CAPTION), (40, 40, 40), -1)
        if running is not None:
            text = f"line {running.line}: {running.sentence}" if running.line else running.sentence
            for row, chunk in enumerate(_wrap(text, 70)[:2]):
                cv2.putText(view, chunk, (10, HEIGHT + 22 + 22 * row), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (80, 230, 255), 1,
                            cv2.LINE_AA)
        yield view


def _wrap(text: str, width: int) -> list[str]:
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return lines + [line] if line else lines


def write_video(timeline: Timeline, path: str | Path, fps: float = 10.0, speed: float = 1.0) -> int:
    """Encode the frames to `path` (.mp4: H.264, .gif); the number of frames written."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise RuntimeError(f"videos need imageio-ffmpeg; {EXTRA}") from None
    gif = str(path).lower().endswith(".gif")
    # a GIF gets one palette made for the whole video (ffmpeg's default palette makes it ~20x larger)
    options = dict(codec="gif", pix_fmt_out="pal8", output_params=[
        "-vf", "split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse=dither=none"]) if gif else dict(
        codec="libx264", pix_fmt_out="yuv420p", output_params=["-movflags", "+faststart"])
    writer = imageio_ffmpeg.write_frames(str(path), (WIDTH, HEIGHT + CAPTION), fps=fps, macro_block_size=8,
                                         ffmpeg_log_level="error", **options)
    writer.send(None)
    written = 0
    try:
        for frame in frames(timeline, fps, speed):
            writer.send(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB).tobytes())
            written += 1
    finally:
        writer.close()
    return written
