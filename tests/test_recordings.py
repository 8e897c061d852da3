"""Recordings: MCAP files read back with the mcap reader, channel by channel; the same seed gives
the same bytes; a recording changes nothing about the run; replay and videos."""

import base64
import json
import os
import socket
import subprocess
import sys
import time

import pytest

pytest.importorskip("foxglove", reason="the recording extra (nlgraph[record]) is not installed")
imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
from mcap.reader import make_reader  # noqa: E402
from mcap_protobuf.decoder import DecoderFactory  # noqa: E402

from nlgraph.cli import main  # noqa: E402
from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.sim.loop import FRAME_EVERY, DT, simulate  # noqa: E402
from nlgraph.sim.mcap import TOPICS, read_mcap, write_mcap  # noqa: E402
from nlgraph.sim.recording import Recorder  # noqa: E402
from nlgraph.sim.video import CAPTION, HEIGHT, WIDTH, write_video  # noqa: E402
from nlgraph.sim.world import load_world  # noqa: E402

from conftest import ROOT  # noqa: E402

SCHEMAS = {"/world": "foxglove.SceneUpdate", "/rover/path": "foxglove.SceneUpdate", "/rover/pose": "foxglove.PoseInFrame",
           "/tf": "foxglove.FrameTransforms", "/ultrasonic/front": "foxglove.LaserScan",
           "/ultrasonic/back": "foxglove.LaserScan", "/ultrasonic/pan": "foxglove.LaserScan",
           "/pan": "foxglove.JointStates", "/camera/image": "foxglove.CompressedImage",
           "/mission/log": "foxglove.Log", "/events": "foxglove.Log"}


def recorded(name, world, seed=0):
    text = (ROOT / "corpus" / f"{name}.txt").read_text(encoding="utf-8")
    instructions = compile_mission(text).instructions
    recorder = Recorder(text)
    result = simulate(instructions, load_world(world), seed=seed, observer=recorder)
    return result, recorder.timeline


@pytest.fixture(scope="module")
def world1_run(tmp_path_factory):
    result, timeline = recorded("table_6_4_world1", "world1")
    path = tmp_path_factory.mktemp("rec") / "run.mcap"
    write_mcap(timeline, path)
    return result, timeline, path


def messages(path):
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        schemas = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        counts = {summary.channels[k].topic: v for k, v in summary.statistics.channel_message_counts.items()}
        return schemas, counts


def test_every_channel_has_its_schema_and_as_many_messages_as_the_run_had(world1_run):
    result, timeline, path = world1_run
    schemas, counts = messages(path)
    assert not timeline.events and set(schemas) == set(TOPICS) - {"/events"}  # a channel appears with its first message
    assert {topic: schemas[topic] for topic in SCHEMAS if topic != "/events"} == {
        topic: name for topic, name in SCHEMAS.items() if topic != "/events"}
    trace = result.trace
    pings = sum(e["event"] == "sensors" for e in trace)
    ticks = round(result.summary["sim_time_s"] / (2 * DT))
    assert counts["/ultrasonic/readings"] == counts["/ultrasonic/front"] == pings
    assert abs(counts["/rover/pose"] - ticks) <= 2 and counts["/tf"] == counts["/rover/pose"] + 1
    assert abs(counts["/camera/image"] - ticks * 2 * DT / (FRAME_EVERY * DT) * 1) <= 2  # 10 Hz
    starts = [e["inst"] for e in trace if e["event"] == "instruction_start"]
    changes = sum(1 for k, inst in enumerate(starts) if k == 0 or starts[k - 1] != inst)
    assert counts["/mission/state"] == changes
    assert counts["/world"] == 1 and counts["/mission/log"] >= 2


def test_every_message_decodes_and_carries_the_run(world1_run):
    result, timeline, path = world1_run
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        last_pose = None
        seen_in_frames = 0
        for _, channel, _, decoded in reader.iter_decoded_messages(topics=[
                "/rover/pose", "/camera/image", "/ultrasonic/front", "/world"]):
            if channel.topic == "/rover/pose":
                last_pose = decoded.pose.position
            elif channel.topic == "/camera/image":
                assert decoded.format == "jpeg" and bytes(decoded.data[:2]) == b"\xff\xd8"
            elif channel.topic == "/ultrasonic/front":
                assert len(decoded.ranges) == 5 and 0.02 < decoded.ranges[0] < 4.1  # metres
            elif channel.topic == "/world":
                assert len(decoded.entities[0].lines[0].points) == 2 * len(load_world("world1").walls)
        for message in reader.iter_messages(topics=["/camera/detection"]):
            seen_in_frames += json.loads(message[2].data)["seen"]
        attachments = {a.name for a in reader.iter_attachments()}
    final = result.summary["final_pose"]
    assert last_pose.x == pytest.approx(final["x_in"] * 0.0254, abs=0.01)
    assert last_pose.y == pytest.approx(final["y_in"] * 0.0254, abs=0.01)
    assert seen_in_frames > 0 and result.summary["ball_seen_at_end"]
    assert attachments == {"mission.txt", "instructions.json", "world.yaml"}


def test_same_seed_same_bytes_other_seed_other_bytes(tmp_path, world1_run):
    _, _, first = world1_run
    _, again = recorded("table_6_4_world1", "world1")
    _, other = recorded("table_6_4_world1", "world1", seed=1)
    write_mcap(again, tmp_path / "again.mcap")
    write_mcap(other, tmp_path / "other.mcap")
    assert (tmp_path / "again.mcap").read_bytes() == first.read_bytes()
    assert (tmp_path / "other.mcap").read_bytes() != first.read_bytes()


def test_recording_changes_nothing_about_the_run():
    text = (ROOT / "corpus" / "table_6_7_maze1_path3.txt").read_text(encoding="utf-8")
    instructions = compile_mission(text).instructions
    plain = simulate(instructions, load_world("maze1"), seed=3)
    watched = simulate(instructions, load_world("maze1"), seed=3, observer=Recorder(text))
    assert plain.summary == watched.summary and plain.trace == watched.trace


def test_a_recording_reads_back_as_the_timeline_it_was_written_from(world1_run):
    _, timeline, path = world1_run
    back = read_mcap(path)
    assert len(back.poses) == len(timeline.poses)
    for (t, x, y, heading), (t2, x2, y2, heading2) in zip(back.poses, timeline.poses, strict=True):
        assert (t, x, y) == pytest.approx((t2, x2, y2), abs=1e-6)
        assert abs((heading - heading2 + 180) % 360 - 180) < 1e-6
    assert back.sonar == timeline.sonar and back.imu == timeline.imu and back.pan == timeline.pan
    assert len(back.cones) == len(timeline.cones) and all(
        abs(a - b) < 2e-3 for ping, again in zip(back.cones, timeline.cones, strict=True)
        for row, row2 in zip(ping, again, strict=True) for a, b in zip(row, row2, strict=True))
    assert back.frames == timeline.frames and back.running == timeline.running and back.events == timeline.events
    assert back.mission == timeline.mission and back.seed == timeline.seed and back.world == timeline.world
    assert back.summary["outcome"] == "completed"


def test_safety_stops_and_collisions_are_events():
    result, timeline = recorded("section_6_2_collision", "open")
    assert result.summary["safety_stops"] == 1
    assert [level for _, level, _ in timeline.events] == ["warning"]
    assert "safety stop" in timeline.events[0][2]


def test_video_lasts_as_long_as_the_run_unless_sped_up(tmp_path, world1_run):
    result, timeline, _ = world1_run
    sim_time = result.summary["sim_time_s"]
    for speed, name in ((1.0, "run.mp4"), (4.0, "fast.mp4")):
        written = write_video(timeline, tmp_path / name, fps=10, speed=speed)
        reader = imageio_ffmpeg.read_frames(str(tmp_path / name))
        meta = next(reader)
        frames = sum(1 for _ in reader)
        assert frames == written == int(sim_time / speed * 10) + 1
        assert meta["size"] == (WIDTH, HEIGHT + CAPTION) and meta["codec"] == "h264"
        assert meta["duration"] == pytest.approx(frames / 10, abs=0.15)


def test_run_record_then_replay_from_the_command_line(tmp_path, capsys):
    record, video = tmp_path / "r.mcap", tmp_path / "r.mp4"
    mission = str(ROOT / "corpus" / "table_6_4_world1.txt")
    assert main(["run", mission, "--record", str(record), "--video", str(video), "--format", "json"]) == 0
    assert record.stat().st_size > 10_000 and video.stat().st_size > 10_000
    assert not list(tmp_path.glob(".*partial*"))
    plot, gif = tmp_path / "again.png", tmp_path / "again.gif"
    assert main(["replay", str(record), "--plot", str(plot), "--gif", str(gif), "--speed", "5"]) == 0
    assert plot.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:3] == b"GIF"


@pytest.mark.parametrize("argv, wanted", [
    (["run", "--record", "x.json"], "a recording is an MCAP file"),
    (["run", "--video", "x.avi"], "the video is an MP4 file"),
    (["run", "--gif", "x.mp4"], "--gif writes a GIF file"),
    (["run", "--video", "x.mp4", "--fps", "0"], "--fps must be greater than 0"),
    (["run", "--record", "x.mcap", "--seeds", "0-3"], "show one run"),
    (["run", "--live", "--port", "70000"], "--port must be from 1 to 65535"),
    (["replay", "x.mcap"], "say what to make from the recording"),
    (["replay", "missing.mcap", "--plot", "x.png"], "no such recording"),
])
def test_bad_recording_options_are_usage_errors(argv, wanted, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert wanted in capsys.readouterr().err


def test_replaying_a_file_that_is_not_a_recording_is_an_error_not_a_traceback(tmp_path, capsys):
    fake = tmp_path / "fake.mcap"
    fake.write_bytes(b"not an mcap file at all")
    assert main(["replay", str(fake), "--plot", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert "not a readable nlgraph recording" in err and "Traceback" not in err


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_live_view_serves_the_run_to_a_websocket_client():
    port = _free_port()
    mission = str(ROOT / "corpus" / "section_6_2_collision.txt")
    process = subprocess.Popen([sys.executable, "-m", "nlgraph", "run", mission, "--live", "--rate", "4",
                                "--port", str(port)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               cwd=ROOT)
    try:
        assert f"ws://127.0.0.1:{port}" in process.stderr.readline()
        with socket.create_connection(("127.0.0.1", port), timeout=5) as client:
            key = base64.b64encode(os.urandom(16)).decode()
            client.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                            f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
                            "Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n").encode())
            received, started = b"", time.monotonic()
            while not (b"/rover/pose" in received and b"/camera/image" in received) and time.monotonic() - started < 5:
                received += client.recv(65536)
        assert received.startswith(b"HTTP/1.1 101") and b"/rover/pose" in received and b"/camera/image" in received
        out, _ = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 3 and "safety stop" in out  # the mission ends in the safety stop it asks for


def test_the_channel_table_in_the_docs_is_the_channels_written():
    import re
    rows = re.findall(r"^\| `(/[^`]+)` \| (.+) \|$", (ROOT / "docs" / "recordings.md").read_text(encoding="utf-8"), re.M)
    assert dict(rows) == TOPICS
    layout = json.loads((ROOT / "docs" / "foxglove" / "nlgraph-layout.json").read_text(encoding="utf-8"))
    named = set(re.findall(r'"(/[a-z/_]+)', json.dumps(layout)))
    assert {topic.split(".")[0] for topic in named} <= set(TOPICS)  # the layout shows only channels we write


def test_live_view_paces_the_run_and_stops_its_server(capsys):
    port = _free_port()
    mission = str(ROOT / "corpus" / "section_6_2_collision.txt")
    started = time.monotonic()
    assert main(["run", mission, "--live", "--rate", "20", "--port", str(port), "--format", "json"]) == 3
    summary = json.loads(capsys.readouterr().out)
    assert time.monotonic() - started >= summary["sim_time_s"] / 20 * 0.9  # paced: not faster than --rate
    deadline = time.monotonic() + 5  # the server is gone once the run ends (its threads stop within moments)
    with pytest.raises(OSError):
        while time.monotonic() < deadline:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            time.sleep(0.1)


def test_a_taken_port_is_a_usage_error(capsys):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["run", "--live", "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert f"cannot serve on 127.0.0.1:{port}" in err and "Traceback" not in err


def test_recording_options_need_the_recording_extra(monkeypatch, capsys, tmp_path):
    import builtins
    real_import = builtins.__import__

    def without_foxglove(name, *args, **kwargs):
        if name == "foxglove":
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", without_foxglove)
    assert main(["run", "--record", str(tmp_path / "x.mcap")]) == 2
    assert "pip install 'nlgraph[record]'" in capsys.readouterr().err
