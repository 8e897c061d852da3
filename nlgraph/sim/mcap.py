"""A run's timeline as an MCAP file for Foxglove (`nlgraph run --record run.mcap`), and back
(`nlgraph replay`). Foxglove's own schemas, in ROS units (metres, radians); every message is
logged at its sim time, so the same run gives the same bytes. Channels: docs/recordings.md."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from nlgraph.sim.generate import to_yaml, variant
from nlgraph.sim.physics import RoverSpec
from nlgraph.sim.recording import Frame, Running, Timeline
from nlgraph.sim.sensors import CONE_DEGREES
from nlgraph.sim.world import World, parse_world

METRES = 0.0254  # per inch
PATH_EVERY = 1.0  # seconds between updates of the drawn path
EXTRA = "install the recording extra: pip install 'nlgraph[record]'"
ERROR_LEVEL = 4  # foxglove.Log's level ERROR

TOPICS = {  # topic -> what it carries (docs/recordings.md is checked against this)
    "/world": "the walls, boxes, ball and goal region (SceneUpdate, once)",
    "/rover/path": "the path driven so far (SceneUpdate, every second)",
    "/rover/pose": "the rover's pose in the world frame (PoseInFrame, 50 Hz)",
    "/tf": "world → base_link → pan_head, and the sonar frames (FrameTransforms)",
    "/ultrasonic/front": "the front sonar's cone: the distance along each of its rays (LaserScan)",
    "/ultrasonic/back": "the back sonar's cone: the distance along each of its rays (LaserScan)",
    "/ultrasonic/pan": "the pan-head sonar's cone: the distance along each of its rays (LaserScan)",
    "/ultrasonic/readings": "the three readings (shortest ray plus noise) in inches, for a plot (JSON)",
    "/imu": "heading, yaw rate and accelerations (JSON)",
    "/pan": "the pan head's angle (JointStates)",
    "/camera/image": "the pan camera's frames with the ball detection drawn (CompressedImage, JPEG, 10 Hz)",
    "/camera/detection": "the ball detection's box in pixels, or not seen (JSON)",
    "/mission/state": "the running instruction and its sentence, at every change (JSON)",
    "/mission/log": "each sentence as it starts running (Log)",
    "/events": "safety stops (warning) and collisions (error) (Log)",
}


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def _load():
    try:
        import foxglove
        import foxglove.messages as m
        from foxglove import channels
    except ImportError:
        raise RuntimeError(f"recording needs foxglove-sdk; {EXTRA}") from None
    return foxglove, m, channels


def _world_data(world: World) -> dict:
    data = variant(world)  # unscaled, unjittered: the world as it is
    data["name"], data["description"] = world.name, world.description
    return data


class Channels:
    """Foxglove channels for one run, in one foxglove Context: what a recording writes and what
    `--live` serves, logged item by item at sim time."""

    def __init__(self, context, world: World):
        foxglove, m, ch = _load()
        self.m, self.world, self.spec = m, world, RoverSpec()
        self.angle = 0.0
        self.last_line: int | None = None

        def typed(kind, topic):
            return kind(topic, context=context)

        def json_channel(topic):
            return foxglove.Channel(topic, schema={"type": "object"}, context=context)

        self.scene, self.path_scene = typed(ch.SceneUpdateChannel, "/world"), typed(ch.SceneUpdateChannel, "/rover/path")
        self.pose_channel, self.tf = typed(ch.PoseInFrameChannel, "/rover/pose"), typed(ch.FrameTransformsChannel, "/tf")
        self.scans = {name: typed(ch.LaserScanChannel, f"/ultrasonic/{name}") for name in ("front", "back", "pan")}
        self.readings, self.imu_channel = json_channel("/ultrasonic/readings"), json_channel("/imu")
        self.pan_channel = typed(ch.JointStatesChannel, "/pan")
        self.image, self.detection = typed(ch.CompressedImageChannel, "/camera/image"), json_channel("/camera/detection")
        self.state, self.sentences = json_channel("/mission/state"), typed(ch.LogChannel, "/mission/log")
        self.events = typed(ch.LogChannel, "/events")

    # message parts
    def stamp(self, t: float):
        ns = _ns(t)
        return self.m.Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)

    def quaternion(self, yaw_deg: float):
        half = math.radians(yaw_deg) / 2
        return self.m.Quaternion(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half))

    def vector(self, x: float, y: float, z: float = 0.0):
        return self.m.Vector3(x=x * METRES, y=y * METRES, z=z * METRES)

    def pose3(self, x: float, y: float, yaw: float, z: float = 0.0):
        return self.m.Pose(position=self.vector(x, y, z), orientation=self.quaternion(yaw))

    def colour(self, r: float, g: float, b: float, a: float = 1.0):
        return self.m.Color(r=r, g=g, b=b, a=a)

    # what happens
    def start(self) -> None:
        """The world as a scene and the fixed sonar frames, at time 0."""
        m, world, spec = self.m, self.world, self.spec
        lines = [m.LinePrimitive(type=m.LinePrimitiveLineType.LineList, thickness=world.wall_thickness * METRES,
                                 points=[m.Point3(x=v * METRES, y=w * METRES, z=0.0) for wall in world.walls
                                         for v, w in ((wall.x1, wall.y1), (wall.x2, wall.y2))],
                                 color=self.colour(0.2, 0.2, 0.2))] if world.walls else []
        height = 12.0
        cubes = [m.CubePrimitive(pose=self.pose3(b.x + b.width / 2, b.y + b.height / 2, 0.0, height / 2),
                                 size=self.vector(b.width, b.height, height), color=self.colour(0.4, 0.4, 0.4))
                 for b in world.boxes]
        if world.goal is not None:
            g = world.goal
            cubes.append(m.CubePrimitive(pose=self.pose3((g.x_min + g.x_max) / 2, (g.y_min + g.y_max) / 2, 0.0),
                                         size=self.vector(g.x_max - g.x_min, g.y_max - g.y_min, 0.2),
                                         color=self.colour(0.3, 0.8, 0.3, 0.3)))
        spheres = []
        if world.ball is not None:
            b, (blue, green, red) = world.ball, world.ball.color
            spheres.append(m.SpherePrimitive(pose=self.pose3(b.x, b.y, 0.0, b.radius),
                                             size=self.vector(*(2 * b.radius,) * 3),
                                             color=self.colour(red / 255, green / 255, blue / 255)))
        self.scene.log(m.SceneUpdate(entities=[m.SceneEntity(timestamp=self.stamp(0.0), frame_id="world", id="world",
                                                             lines=lines, cubes=cubes, spheres=spheres)]), log_time=0)
        fixed = [("base_link", "sonar_front", spec.length / 2, 0.0), ("base_link", "sonar_back", -spec.length / 2, 180.0)]
        self.tf.log(m.FrameTransforms(transforms=[
            m.FrameTransform(timestamp=self.stamp(0.0), parent_frame_id=parent, child_frame_id=child,
                             translation=self.vector(dx, 0.0), rotation=self.quaternion(yaw))
            for parent, child, dx, yaw in fixed]), log_time=0)

    def pose(self, t: float, x: float, y: float, heading: float) -> None:
        m = self.m
        self.pose_channel.log(m.PoseInFrame(timestamp=self.stamp(t), frame_id="world", pose=self.pose3(x, y, heading)),
                              log_time=_ns(t))
        self.tf.log(m.FrameTransforms(transforms=[
            m.FrameTransform(timestamp=self.stamp(t), parent_frame_id="world", child_frame_id="base_link",
                             translation=self.vector(x, y), rotation=self.quaternion(heading)),
            m.FrameTransform(timestamp=self.stamp(t), parent_frame_id="base_link", child_frame_id="pan_head",
                             translation=self.vector(self.spec.pan_offset, 0.0), rotation=self.quaternion(self.angle))]),
            log_time=_ns(t))

    def path(self, t: float, points: list[tuple[float, float]]) -> None:
        m = self.m
        self.path_scene.log(m.SceneUpdate(entities=[m.SceneEntity(
            timestamp=self.stamp(t), frame_id="world", id="path", lines=[m.LinePrimitive(
                type=m.LinePrimitiveLineType.LineStrip, thickness=0.02,
                points=[m.Point3(x=x * METRES, y=y * METRES, z=0.0) for x, y in points],
                color=self.colour(0.1, 0.4, 0.9))])]), log_time=_ns(t))

    def sonar(self, t: float, front: float, back: float, pan: float, cones: tuple[tuple[float, ...], ...]) -> None:
        """Each sonar's cone as a scan of its rays (the geometry; nearest hit per ray), and the
        three readings (the shortest ray plus the sensor's noise) as JSON."""
        half = math.radians(CONE_DEGREES / 2)
        for (name, frame), rays in zip((("front", "sonar_front"), ("back", "sonar_back"), ("pan", "pan_head")), cones,
                                       strict=True):
            self.scans[name].log(self.m.LaserScan(timestamp=self.stamp(t), frame_id=frame, pose=self.pose3(0.0, 0.0, 0.0),
                                                  start_angle=-half, end_angle=half, ranges=[r * METRES for r in rays]),
                                 log_time=_ns(t))
        self.readings.log({"t": t, "front_in": front, "back_in": back, "pan_in": pan}, log_time=_ns(t))

    def imu(self, t: float, heading: float, rate: float, ax: float, ay: float) -> None:
        self.imu_channel.log({"t": t, "heading_deg": heading, "yaw_rate_rad_s": rate, "accel_forward_in_s2": ax,
                              "accel_left_in_s2": ay}, log_time=_ns(t))

    def pan(self, t: float, angle: float) -> None:
        self.angle = angle
        self.pan_channel.log(self.m.JointStates(timestamp=self.stamp(t), joints=[
            self.m.JointState(name="pan", position=math.radians(angle))]), log_time=_ns(t))

    def frame(self, frame: Frame) -> None:
        self.image.log(self.m.CompressedImage(timestamp=self.stamp(frame.t), frame_id="camera", data=frame.jpeg,
                                              format="jpeg"), log_time=_ns(frame.t))
        box = dict(zip(("x", "y", "width", "height"), frame.ball, strict=True)) if frame.ball else {}
        self.detection.log({"t": frame.t, "seen": frame.ball is not None, **box}, log_time=_ns(frame.t))

    def running(self, entry: Running) -> None:
        self.state.log({"t": entry.t, "inst": entry.inst, "sentence": entry.sentence, "line": entry.line},
                       log_time=_ns(entry.t))
        if entry.line != self.last_line:  # a loop re-runs its instructions every pass: log the sentence once
            self.last_line = entry.line
            self.sentences.log(self.m.Log(timestamp=self.stamp(entry.t), level=self.m.LogLevel.Info,
                                          message=entry.sentence, name="mission", file="mission.txt", line=entry.line),
                               log_time=_ns(entry.t))

    def event(self, t: float, level: str, text: str) -> None:
        m = self.m
        self.events.log(m.Log(timestamp=self.stamp(t), level=m.LogLevel.Error if level == "error" else m.LogLevel.Warning,
                              message=text, name="broker"), log_time=_ns(t))


def log_new(channels: Channels, timeline: Timeline, since: dict[str, float] | None = None) -> dict[str, float]:
    """Log what the timeline holds beyond `since` (how many of each kind were logged before), in
    time order within each kind; returns the new counts. A recording logs everything at once,
    the live view a tick's worth at a time."""
    done = dict(since or {})
    poses, pans = timeline.poses, timeline.pan
    pan_index = int(done.get("pan", 0))
    for k in range(int(done.get("poses", 0)), len(poses)):
        t, x, y, heading = poses[k]
        while pan_index < len(pans) and pans[pan_index][0] <= t:  # the pan head's angle at this pose
            channels.pan(*pans[pan_index])
            pan_index += 1
        channels.pose(t, x, y, heading)
        if t >= done.get("next_path", 0.0) or k == len(poses) - 1:
            done["next_path"] = t + PATH_EVERY
            channels.path(t, [(px, py) for _, px, py, _ in poses[:k + 1]])
    for t, angle in pans[pan_index:]:
        channels.pan(t, angle)
    first = int(done.get("sonar", 0))
    for (t, front, back, pan), cones in zip(timeline.sonar[first:], timeline.cones[first:], strict=True):
        channels.sonar(t, front, back, pan, cones)
    for sample in timeline.imu[int(done.get("imu", 0)):]:
        channels.imu(*sample)
    for frame in timeline.frames[int(done.get("frames", 0)):]:
        channels.frame(frame)
    for entry in timeline.running[int(done.get("running", 0)):]:
        channels.running(entry)
    for t, level, text in timeline.events[int(done.get("events", 0)):]:
        channels.event(t, level, text)
    done.update(pan=len(timeline.pan), poses=len(poses), sonar=len(timeline.sonar), imu=len(timeline.imu),
                frames=len(timeline.frames), running=len(timeline.running), events=len(timeline.events))
    return done


def write_mcap(timeline: Timeline, path: str | Path) -> None:
    """Write the timeline to `path` (replacing it)."""
    foxglove, _, _ = _load()
    from foxglove.mcap import MCAPWriteOptions

    context = foxglove.Context()
    options = MCAPWriteOptions(compression_threads=0)  # one thread: the same bytes every time
    with foxglove.open_mcap(str(path), allow_overwrite=True, context=context, writer_options=options) as writer:
        channels = Channels(context, timeline.world)
        channels.start()
        log_new(channels, timeline)
        end = _ns(timeline.poses[-1][0]) if timeline.poses else 0
        writer.write_metadata("run", {"seed": str(timeline.seed), "world": timeline.world.name,
                                      "summary": json.dumps(timeline.summary, sort_keys=True, default=str)})
        for name, media, data in (("mission.txt", "text/plain", timeline.mission.encode("utf-8")),
                                  ("instructions.json", "application/json",
                                   json.dumps(list(timeline.instructions), indent=2).encode("utf-8")),
                                  ("world.yaml", "application/yaml", to_yaml(_world_data(timeline.world)).encode("utf-8"))):
            writer.attach(log_time=end, create_time=end, name=name, media_type=media, data=data)


def read_mcap(path: str | Path) -> Timeline:
    """The timeline a recording holds (raises ValueError when the file is not one of ours)."""
    try:
        from mcap.decoder import DecoderFactory as JSONDecoders
        from mcap.reader import make_reader
        from mcap_protobuf.decoder import DecoderFactory
    except ImportError:
        raise RuntimeError(f"replaying needs the mcap reader; {EXTRA}") from None

    class JSONDecoderFactory(JSONDecoders):
        def decoder_for(self, message_encoding, schema):
            return json.loads if message_encoding == "json" else None

    factories = [DecoderFactory(), JSONDecoderFactory()]
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=factories)
        attachments = {a.name: a.data for a in reader.iter_attachments()}
        metadata = {r.name: r.metadata for r in reader.iter_metadata()}
        if not {"mission.txt", "instructions.json", "world.yaml"} <= attachments.keys() or "run" not in metadata:
            raise ValueError("this MCAP file is not an nlgraph recording (no mission, world or run record)")
        world = parse_world(attachments["world.yaml"].decode("utf-8"), "world.yaml")
        run: dict[str, Any] = metadata["run"]
        timeline = Timeline(world, json.loads(attachments["instructions.json"]), attachments["mission.txt"].decode("utf-8"),
                            int(run["seed"]), summary=json.loads(run["summary"]))
        stream.seek(0)
        reader = make_reader(stream, decoder_factories=factories)
        boxes: dict[float, tuple[int, int, int, int] | None] = {}
        scans: dict[float, dict[str, tuple[float, ...]]] = {}
        jpegs: list[tuple[float, bytes]] = []
        for _, channel, message, decoded in reader.iter_decoded_messages(
                topics=["/rover/pose", "/pan", "/ultrasonic/readings", "/ultrasonic/front", "/ultrasonic/back",
                        "/ultrasonic/pan", "/imu", "/camera/image", "/camera/detection",
                        "/mission/state", "/events"]):
            t = message.log_time / 1e9
            topic = channel.topic
            if topic == "/rover/pose":
                q = decoded.pose.orientation
                heading = math.degrees(2 * math.atan2(q.z, q.w)) % 360
                timeline.poses.append((t, decoded.pose.position.x / METRES, decoded.pose.position.y / METRES, heading))
            elif topic == "/pan":
                timeline.pan.append((t, math.degrees(decoded.joints[0].position)))
            elif topic == "/ultrasonic/readings":
                timeline.sonar.append((t, decoded["front_in"], decoded["back_in"], decoded["pan_in"]))
            elif topic.startswith("/ultrasonic/"):
                scans.setdefault(t, {})[topic] = tuple(round(r / METRES, 3) for r in decoded.ranges)
            elif topic == "/imu":
                timeline.imu.append((t, decoded["heading_deg"], decoded["yaw_rate_rad_s"], decoded["accel_forward_in_s2"],
                                     decoded["accel_left_in_s2"]))
            elif topic == "/camera/image":
                jpegs.append((t, bytes(decoded.data)))
            elif topic == "/camera/detection":
                boxes[t] = (decoded["x"], decoded["y"], decoded["width"], decoded["height"]) if decoded["seen"] else None
            elif topic == "/mission/state":
                timeline.running.append(Running(decoded["t"], decoded["inst"], decoded["sentence"], decoded["line"]))
            elif topic == "/events":
                timeline.events.append((t, "error" if decoded.level == ERROR_LEVEL else "warning", decoded.message))
        timeline.frames = [Frame(t, jpeg, boxes.get(t)) for t, jpeg in jpegs]
        timeline.cones = [tuple(scans[t][f"/ultrasonic/{name}"] for name in ("front", "back", "pan"))
                          for t, *_ in timeline.sonar]
    return timeline
