"""Recording a run on real ROS, as the middleware's own tools would: on ROS 2 an MCAP file in the
`ros2` profile (each topic's CDR bytes as they crossed the wire, schemas as `ros2msg` text — what
`ros2 bag record -s mcap` writes; rosbag2 has no PyPI wheel), on ROS 1 `rosbag record`'s .bag.
Either opens in Foxglove; `.bag` also plays back with `rosbag play`."""

from __future__ import annotations

import re
import shutil
import signal
import subprocess
import sysconfig
import threading
from pathlib import Path

from nlgraph.ros.link import message_class
from nlgraph.ros.topics import all_topic_names, message_type

PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
              "int64", "uint64", "string", "wstring"}


def _msg_text(kind: str) -> str:
    """The .msg file of `pkg/msg/Type`: the ROS 2 wheels install it as data, in the environment's share/."""
    package, _, name = kind.split("/")
    return (Path(sysconfig.get_paths()["data"]) / "share" / package / "msg" / f"{name}.msg").read_text(encoding="utf-8")


def _field_types(text: str, package: str) -> list[str]:
    """The message types a .msg text's fields use (constants and primitives left out)."""
    found = []
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if len(words) < 2 or "=" in line.split("#", 1)[0]:
            continue  # nothing, or a constant (`uint8 ULTRASOUND=0`)
        base = re.sub(r"(\[[^\]]*\]|<=\d+)+$", "", words[0])
        if base in PRIMITIVES:
            continue
        found.append(base.replace("/", "/msg/") if "/" in base else f"{package}/msg/{base}")
    return found


def ros2_definition(kind: str) -> str:
    """A type's full ros2msg definition: its .msg text, then every type it uses, each after a line
    of 80 `=` and `MSG: pkg/msg/Type` (the convention MCAP readers decode)."""
    texts: dict[str, str] = {}
    pending = [kind]
    while pending:
        current = pending.pop(0)
        texts[current] = _msg_text(current)
        pending += [used for used in _field_types(texts[current], current.split("/")[0])
                    if used not in texts and used not in pending]
    parts = [texts[kind].rstrip("\n")]
    parts += ["=" * 80 + f"\nMSG: {used}\n" + text.rstrip("\n") for used, text in texts.items() if used != kind]
    return "\n".join(parts) + "\n"


class Ros2Recorder:
    """Subscribes to every topic of the run (serialized, not decoded) and writes them to MCAP,
    stamped with the robot's clock."""

    def __init__(self, link, path: str, clock):
        from mcap.writer import Writer

        self._lock = threading.Lock()
        self._stream = open(path, "wb")
        self._writer: Writer | None = Writer(self._stream)
        writer = self._writer
        writer.start(profile="ros2", library="nlgraph")
        self._clock = clock
        self._sequence = 0
        self.messages = 0
        self._heard: dict[int, threading.Event] = {}  # channel -> set once a message of it is written
        self._channels: dict[str, int] = {}
        schemas: dict[str, int] = {}
        for topic in sorted(all_topic_names()):
            kind, depth = message_type(topic)
            if kind not in schemas:  # one schema per type, its .msg files read once
                schemas[kind] = writer.register_schema(kind, "ros2msg", ros2_definition(kind).encode())
            channel = writer.register_channel(topic, "cdr", schemas[kind])
            self._channels[topic], self._heard[channel] = channel, threading.Event()
            link.node.create_subscription(message_class(kind), topic,
                                          lambda data, channel=channel: self._write(channel, data), depth, raw=True)
            link.subscribed.add(topic)  # so the start waits for the nodes' publishers to reach the recorder

    def _write(self, channel: int, data: bytes) -> None:
        with self._lock:
            if self._writer is None:
                return
            stamp = int(round(self._clock() * 1e9))
            self._writer.add_message(channel, log_time=stamp, data=data, publish_time=stamp, sequence=self._sequence)
            self._sequence += 1
            self.messages += 1
        self._heard[channel].set()

    def wait_for(self, topic: str, seconds: float) -> bool:
        """Wait (up to `seconds` of wall time) until a message on `topic` is written: the launcher
        hears the broker's last status on a subscription of its own, and the executor may not yet
        have handed the same message to this one when the run ends."""
        return self._heard[self._channels[topic]].wait(seconds)

    def close(self) -> None:
        with self._lock:
            if self._writer is not None:
                self._writer.finish()
                self._stream.close()
                self._writer = None


class Ros1Recorder:
    """`rosbag record` of every topic of the run, stopped with SIGINT so it closes the bag."""

    def __init__(self, path: str):
        executable = shutil.which("rosbag")
        if executable is None:
            raise RuntimeError("rosbag is not installed: apt-get install python3-rosbag (docs/ros.md)")
        self.path = path
        topics = sorted(all_topic_names())
        self._process = subprocess.Popen([executable, "record", "--tcpnodelay", "-O", path, *topics],
                                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def close(self) -> None:
        if self._process.poll() is None:
            self._process.send_signal(signal.SIGINT)
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        active = Path(self.path + ".active")
        if active.exists() and not Path(self.path).exists():
            active.rename(self.path)
