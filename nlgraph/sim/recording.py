"""What a recording keeps of a run: a timeline of plain data (poses, sonar readings, IMU, pan
angle, JPEG camera frames with the ball detection, the running sentence, safety stops and
collisions), collected by an observer of the simulation. MCAP files (`nlgraph/sim/mcap.py`)
and videos (`nlgraph/sim/video.py`) are written from a timeline, and `nlgraph replay` reads one
back from an MCAP file, so a video made from a recording equals one made from the run."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from nlgraph.instruction import InstructionLike, source_of
from nlgraph.sim.camera import ball_box
from nlgraph.sim.world import World

if TYPE_CHECKING:
    from nlgraph.sim.loop import Simulation, SimResult

JPEG_QUALITY = 85
BOX_COLOUR = (0, 255, 0)  # BGR: the ball detection drawn on recorded frames


@dataclass(frozen=True, slots=True)
class Frame:
    t: float
    jpeg: bytes  # the pan camera's view as the ball tracker saw it, its detection drawn on it
    ball: tuple[int, int, int, int] | None  # the detection's box in pixels, when the tracker sees the ball


@dataclass(frozen=True, slots=True)
class Running:
    """The instruction running from `t` on, and the sentence it came from."""

    t: float
    inst: int
    sentence: str
    line: int


@dataclass
class Timeline:
    world: World
    instructions: Sequence[InstructionLike]
    mission: str  # the mission's text
    seed: int
    poses: list[tuple[float, float, float, float]] = field(default_factory=list)  # t, x, y (in), heading (deg)
    pan: list[tuple[float, float]] = field(default_factory=list)  # t, pan head angle (deg, 0 = ahead, left +)
    sonar: list[tuple[float, float, float, float]] = field(default_factory=list)  # t, front, back, pan (in)
    cones: list[tuple[tuple[float, ...], ...]] = field(default_factory=list)  # per ping: each sonar's ray distances (in)
    imu: list[tuple[float, float, float, float, float]] = field(default_factory=list)  # t, heading, yaw rate, ax, ay
    frames: list[Frame] = field(default_factory=list)
    running: list[Running] = field(default_factory=list)  # one entry per change of instruction
    events: list[tuple[float, str, str]] = field(default_factory=list)  # t, "warning" | "error", what happened
    summary: dict[str, Any] = field(default_factory=dict)


def sentence_of(instruction: InstructionLike) -> tuple[str, int]:
    source = source_of(instruction)
    return str(source.get("text", "")), int(source.get("line", 0))


class Recorder:
    """A simulation observer that fills a Timeline; it reads the run and never changes it."""

    def __init__(self, mission: str):
        self.mission = mission
        self.timeline: Timeline | None = None
        self.sentences: list[tuple[str, int]] = []  # each instruction's (sentence, line)

    def tick(self, sim: Simulation, now: float, frame: np.ndarray | None, pinged: bool, events: list) -> None:
        if self.timeline is None:
            self.timeline = Timeline(sim.world, sim.instructions, self.mission, sim.seed)
            self.sentences = [sentence_of(instruction) for instruction in sim.instructions]
        timeline = self.timeline
        x, y, heading = sim.hardware.pose
        t = round(now, 3)
        timeline.poses.append((t, x, y, heading % 360))
        if pinged:
            latest = sim.ultrasonic.latest
            timeline.sonar.append((t, latest["front"], latest["back"], latest["pan"]))
            timeline.cones.append(tuple(tuple(round(float(d), 3) for d in row) for row in sim.hardware.cones))
        if frame is not None:
            imu = sim.hardware.imu()
            timeline.imu.append((t, imu["heading"], imu["yaw_rate"], imu["accel_forward"], imu["accel_left"]))
            timeline.pan.append((t, sim.hardware.head.angle))
            box = ball_box(frame) if sim.tracking.seen else None  # the tracker has just looked at this frame
            if box is not None:
                x0, y0, w, h = box
                frame = frame.copy()
                cv2.rectangle(frame, (x0 - 2, y0 - 2), (x0 + w + 1, y0 + h + 1), BOX_COLOUR, 1)
            ok, jpeg = cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
            if ok:
                timeline.frames.append(Frame(t, jpeg.tobytes(), box))
        for event in events:
            if event.kind == "start" and (not timeline.running or timeline.running[-1].inst != event.inst):
                text, line = self.sentences[event.inst]
                timeline.running.append(Running(round(event.time, 3), event.inst, text, line))
            elif event.kind == "safety_stop":
                timeline.events.append((round(event.time, 3), "warning", f"safety stop at instruction {event.inst} "
                                        f"({event.detail.get('sensor')} sensor {event.detail.get('distance_in')} in)"))

    def finish(self, sim: Simulation, result: SimResult) -> None:
        if self.timeline is None:  # the run ended before its first tick
            self.timeline = Timeline(sim.world, sim.instructions, self.mission, sim.seed)
        if result.summary["collisions"]:
            self.timeline.events.append((result.summary["sim_time_s"], "error",
                                         f"collision at instruction {result.summary.get('collision_inst')}"))
        self.timeline.summary = dict(result.summary)
