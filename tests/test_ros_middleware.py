"""The thesis's nodes on real middleware — ROS 2 (rclpy from the PyPI wheels) and ROS 1 (rospy from
Debian, on a rosmaster of the run's own) — each node its own process, the sim as the robot, on
loopback: the same outcomes as the in-process bus, the topics docs/ros.md lists, and the watchdog
when a node dies.

ROS 1's rospy imports only under Debian's own Python: .ci/run runs the `ros1` cases in a venv made
from /usr/bin/python3; under any other Python they are skipped, saying so."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from nlgraph.compiler import compile_mission
from nlgraph.kinds import Outcome
from nlgraph.ros.launch import Fault, LaunchError, Launcher, run_on_ros
from nlgraph.ros.topics import HARDWARE_TOPICS, all_topic_names
from nlgraph.sim.loop import simulate
from nlgraph.sim.world import load_world

from conftest import ROOT

MISSING = {"ros2": "ROS 2 wheels not installed: pip install 'nlgraph[ros2]'",
           "ros1": "rospy does not import under this Python (Debian's /usr/bin/python3 only; .ci/run runs these there)"}


@pytest.fixture(scope="module", params=["ros2", "ros1"])
def transport(request):
    if importlib.util.find_spec("rclpy" if request.param == "ros2" else "rospy") is None:
        pytest.skip(MISSING[request.param])
    return request.param


RATE = 1.0  # real time, as on a rover: the watchdog's bounds are robot time, and CI machines are loaded


def mission(name: str):
    return compile_mission((ROOT / "corpus" / f"{name}.txt").read_text(), name).instructions


def both(transport: str, name: str, world: str, max_time: float):
    instructions = mission(name)
    in_process = simulate(instructions, load_world(world), seed=0, max_time=max_time).summary
    return in_process, run_on_ros(instructions, load_world(world), seed=0, max_time=max_time, rate=RATE,
                                  transport=transport)


@pytest.fixture(scope="module")
def safety_stop(transport):
    return both(transport, "section_6_2_collision", "open", 40)


def test_the_safety_stop_holds_on_ros_as_on_the_bus(safety_stop):
    in_process, ros = safety_stop
    assert in_process["outcome"] == ros.summary["outcome"] == Outcome.SAFETY_STOP
    assert ros.summary["collisions"] == 0 and ros.summary["safety_stops"] == 1
    assert ros.summary["safety_stop"]["sensor"] == "front" and 0 < ros.summary["safety_stop"]["distance_in"] < 8
    assert abs(ros.summary["final_pose"]["y_in"] - in_process["final_pose"]["y_in"]) < 3  # stops where the bus does


def test_the_graph_has_the_documented_topics_and_types(safety_stop):
    topics = safety_stop[1].topics
    assert all_topic_names() <= set(topics)
    for topic, (kind, _, _) in HARDWARE_TOPICS.items():
        assert topics[topic] == [kind], topic
    for topic in ("/instruction", "/status", "/sensors", "/movement", "/get_movement_data/request"):
        assert topics[topic] == ["std_msgs/msg/String"]


def test_every_node_process_exits_at_shutdown(safety_stop):
    assert safety_stop[1].killed_at_shutdown == ()  # each node left on SIGTERM, none needed SIGKILL


def test_table_6_4_tracks_the_ball_on_ros(transport):
    in_process, ros = both(transport, "table_6_4_world1", "world1", 60)
    assert in_process["outcome"] == ros.summary["outcome"] == Outcome.COMPLETED
    assert in_process["ball_seen_at_end"] and ros.summary["ball_seen_at_end"]
    assert abs(ros.summary["sim_time_s"] - in_process["sim_time_s"]) < 5


def test_a_maze_mission_reaches_its_goal_on_ros(transport):
    in_process, ros = both(transport, "table_6_7_maze1_path3", "maze1", 120)
    for summary in (in_process, ros.summary):
        assert summary["outcome"] == Outcome.COMPLETED and summary["goal_reached"] and summary["ball_seen"]
        assert summary["collisions"] == 0


def test_the_clock_waits_for_a_starved_node(transport):
    # a node stopped for 0.4 wall seconds (as a loaded machine starves one) just before a timed move
    # ends: the robot's clock waits for it, so the move still ends on time; run on, it went 2.9 in too
    # far. Held, it may still end up to NODE_LEAD late, and on a CI machine whose other test worker
    # loads the second core it went 1.2 in too far (within 0.1 s at 12 in/s)
    if transport == "ros1":
        pytest.skip("the clock's hold is the launcher's, the same for both transports: ROS 2 shows it")
    instructions = compile_mission("move forward for 3 seconds. stop").instructions
    in_process = simulate(instructions, load_world("open"), seed=0, max_time=20).summary
    ros = run_on_ros(instructions, load_world("open"), seed=0, max_time=20, rate=RATE, transport=transport,
                     faults=[Fault(2.8, "pause", "message_broker")]).summary
    assert ros["outcome"] == in_process["outcome"] == Outcome.COMPLETED
    assert ros["clock_held_s"] > 0.2
    assert abs(ros["path_length_in"] - in_process["path_length_in"]) < 2.0


def _shared_memory() -> set[str]:
    folder = Path("/dev/shm")
    return {p.name for p in folder.glob("fastdds_*")} if folder.is_dir() else set()


@pytest.mark.parametrize("node", ["movement", "message_broker", "ultrasonic"])
def test_killing_a_node_stops_the_rover(transport, node):
    before = _shared_memory()
    ros = run_on_ros(mission("section_6_2_collision"), load_world("open"), max_time=20, rate=RATE,
                     transport=transport, faults=[Fault(2.0, "kill", node)])
    # Fast DDS talks over UDP: a killed node leaves no shared-memory port that could stall the sim
    assert _shared_memory() - before == set()
    summary = ros.summary
    assert summary["outcome"] == Outcome.WATCHDOG_STOP and summary["watchdog"]["lost"].startswith(node)
    assert summary["collisions"] == 0
    assert ros.stopped_after_fault_s is not None and ros.stopped_after_fault_s < 1.5  # docs/ros.md: the bound
    assert summary["sim_time_s"] < 6


def test_a_restarted_node_never_drives_on_old_commands(transport):
    ros = run_on_ros(mission("section_6_2_collision"), load_world("open"), max_time=20, rate=RATE,
                     transport=transport, faults=[Fault(2.0, "restart", "movement")])
    assert ros.summary["outcome"] == Outcome.WATCHDOG_STOP
    assert ros.drive_commands_after_restart == 0
    assert ros.stopped_after_fault_s is not None and ros.stopped_after_fault_s < 1.5


def test_a_node_that_cannot_start_is_reported_with_its_output():
    if importlib.util.find_spec("rclpy") is None:
        pytest.skip(MISSING["ros2"])
    launcher = Launcher([], load_world("open"))
    try:
        with pytest.raises(LaunchError, match="navigator node exited at start-up") as error:
            launcher.start(["navigator"])
        assert "invalid choice" in str(error.value)
    finally:
        launcher.stop()


def _recorded(transport: str, path) -> dict[str, list]:
    """topic -> its messages, decoded, read back from the run's recording."""
    messages: dict[str, list] = {}
    if transport == "ros2":
        from mcap.reader import make_reader
        from mcap_ros2.decoder import DecoderFactory

        with open(path, "rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            assert reader.get_header().profile == "ros2"
            for _, channel, _, message in reader.iter_decoded_messages():
                messages.setdefault(channel.topic, []).append(message)
    else:
        import rosbag

        with rosbag.Bag(str(path)) as bag:
            for topic, message, _ in bag.read_messages():
                messages.setdefault(topic, []).append(message)
    return messages


def test_nlgraph_run_on_ros_prints_the_summary_and_records_every_topic(transport, tmp_path):
    path = tmp_path / ("run.bag" if transport == "ros1" else "run.mcap")
    out = subprocess.run([sys.executable, "-m", "nlgraph", "run", str(ROOT / "corpus" / "table_6_1_basic.txt"),
                          f"--{transport}", "--format", "json", "--max-time", "60", "--record", str(path)],
                         capture_output=True, text=True, timeout=150)
    assert out.returncode == 0, out.stdout + out.stderr
    summary = json.loads(out.stdout)
    assert summary["outcome"] == "completed" and summary["transport"] == transport
    assert summary["instructions_executed"] == 6
    messages = _recorded(transport, path)
    silent = {"/set_movement_data/request", "/set_movement_data/reply", "/get_ultrasonic_data/request",
              "/get_ultrasonic_data/reply", "/ultrasonic", "/pan", "/pan_tilt/command"}  # 6.1 sets no speed, never pans
    assert all_topic_names() - silent <= set(messages)
    assert max(m.linear.x for m in messages["/cmd_vel"]) > 0.1  # m/s: the rover drove
    assert {m.radiation_type for m in messages["/ultrasonic/front"]} == {0}  # ULTRASOUND
    statuses = [json.loads(m.data) for m in messages["/status"]]
    assert statuses[-1]["outcome"] == "completed"
    sent = [json.loads(m.data) for m in messages["/instruction"]]
    instructions = [m["inst_count"] for m in sent if "inst_type" in m]  # (the rest: stops after timed moves)
    assert instructions == list(range(6))  # the six RUN instructions, in order


def test_nodes_started_alone_run_a_mission_as_on_a_rover(transport, tmp_path):
    """`nlgraph node NAME` for each node, `nlgraph node sim` standing in for the rover's driver."""
    from contextlib import nullcontext

    from nlgraph.ros.launch import claim_domain, ros1_master

    environment = dict(os.environ)
    domain, lock = claim_domain() if transport == "ros2" else (None, None)
    flag = f"--{transport}"
    started = []
    try:
        with ros1_master() if transport == "ros1" else nullcontext() as uri:
            if uri:
                environment.update(ROS_MASTER_URI=uri, ROS_HOSTNAME="127.0.0.1")
            else:
                environment["ROS_DOMAIN_ID"] = str(domain)
            nlgraph = [sys.executable, "-m", "nlgraph", "node"]
            for name in ("sim", "arbiter", "movement", "pan", "ultrasonic", "timer", "ball_tracking"):
                options = ["--world", "open", "--max-time", "60"] if name == "sim" else ["--use-sim-time"]
                with open(tmp_path / f"{name}.log", "w") as log:
                    started.append(subprocess.Popen(nlgraph + [name, flag, *options], env=environment, stderr=log))
            broker = subprocess.run(nlgraph + ["message_broker", flag, "--use-sim-time", "--mission",
                                               str(ROOT / "corpus" / "table_6_1_basic.txt")],
                                    env=environment, capture_output=True, text=True, timeout=120)
    finally:
        for process in started:
            process.terminate()
            process.wait(timeout=10)
        if lock is not None:
            lock.close()
    logs = "".join(f"\n{log.stem}: {log.read_text()[-600:]}" for log in sorted(tmp_path.glob("*.log")))
    assert broker.returncode == 0, broker.stdout + broker.stderr + logs
    assert "waiting for the other six nodes" in broker.stderr
    lines = broker.stdout.splitlines()
    assert [line.split("instruction")[1].split()[0] for line in lines if " instruction " in line] == list("012345")
    assert lines[-1] == "outcome   completed after 6 instructions"


def test_a_ros1_node_without_a_master_says_so_instead_of_waiting():
    if importlib.util.find_spec("rospy") is None:
        pytest.skip(MISSING["ros1"])
    out = subprocess.run([sys.executable, "-m", "nlgraph", "node", "timer", "--ros1"], capture_output=True, text=True,
                         timeout=60, env={**os.environ, "ROS_MASTER_URI": "http://127.0.0.1:1/"})
    assert out.returncode == 2
    assert "no ROS master answers at http://127.0.0.1:1/: start `roscore`" in out.stderr
