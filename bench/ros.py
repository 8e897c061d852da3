"""The nodes' transports side by side, in one run: `python bench/ros.py` (or `python bench/run.py ros`).

For each transport: the round trip of a node message (JSON in std_msgs/String, as the thesis's
topics carry) to an echo node and back, p50 and p99 over 500 messages at 100 Hz; and thesis table
6.1 run start to end (start-up until every node is ready, the mission at real time, shutdown).
ROS 1 runs under a Python that can import rospy (Debian's: `.venv-ros1/bin/python`, made by
.ci/run, or --ros1-python); the figures of a transport that cannot run here say why.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

MESSAGES = 500
PERIOD = 0.01


def _round_trips(publish, replies: dict, arrived: threading.Event) -> list[float]:
    times = []
    for sequence in range(MESSAGES + 20):
        arrived.clear()
        started = time.perf_counter()
        publish({"seq": sequence, "pad": "x" * 120})  # about an instruction message's size
        if arrived.wait(1.0) and replies.get("seq") == sequence and sequence >= 20:  # the first 20 warm up
            times.append(time.perf_counter() - started)
        time.sleep(PERIOD)
    return times


def _summary(times: list[float]) -> dict:
    if len(times) < MESSAGES // 2:
        return {"lost": MESSAGES - len(times)}
    ordered = sorted(times)
    return {"p50_ms": 1e3 * statistics.median(ordered), "p99_ms": 1e3 * ordered[int(0.99 * (len(ordered) - 1))],
            "lost": MESSAGES - len(times)}


def latency_bus() -> dict:
    from nlgraph.sim.bus import Bus

    bus = Bus()
    caller, echo = bus.port("caller"), bus.port("echo")
    echo.subscribe("bench/ping", lambda m: echo.publish("bench/pong", m))
    got: list = []
    caller.subscribe("bench/pong", got.append)
    times = []
    for sequence in range(MESSAGES):
        started = time.perf_counter()
        caller.publish("bench/ping", {"seq": sequence, "pad": "x" * 120})
        bus.spin()
        times.append(time.perf_counter() - started)
    return _summary(times)


def _echo(link) -> None:
    link.subscribe_json("bench/ping", lambda m: link.publish_json("bench/pong", m))


def latency(transport: str, processes: int) -> dict:
    """Round trips through an echo node in this process (1) or another one (2)."""
    from nlgraph.ros import open_link

    link = open_link(transport, "bench_caller")
    replies: dict = {}
    arrived = threading.Event()

    def on_pong(message: dict) -> None:
        replies.update(message)
        arrived.set()
    link.subscribe_json("bench/pong", on_pong)
    echo_process = None
    echo_link = None
    if processes == 1:
        echo_link = open_link(transport, "bench_echo")
        _echo(echo_link)
    else:
        echo_process = subprocess.Popen([sys.executable, __file__, "echo", transport], stdin=subprocess.DEVNULL)
    time.sleep(2.0)  # discovery
    try:
        return _summary(_round_trips(lambda m: link.publish_json("bench/ping", m), replies, arrived))
    finally:
        if echo_process is not None:
            echo_process.terminate()
            echo_process.wait()
        for opened in (echo_link, link):
            if opened is not None:
                opened.close()


def mission(transport: str) -> dict:
    from nlgraph.compiler import compile_mission
    from nlgraph.ros.launch import Launcher, run_on_ros
    from nlgraph.sim.loop import simulate
    from nlgraph.sim.world import load_world

    instructions = compile_mission((ROOT / "corpus" / "table_6_1_basic.txt").read_text()).instructions
    world = load_world("open")
    if transport == "bus":
        started = time.perf_counter()
        summary = simulate(instructions, world, seed=0, record_trace=False).summary
        return {"run_s": time.perf_counter() - started, "outcome": str(summary["outcome"]),
                "sim_s": summary["sim_time_s"]}
    if transport == "ros1":  # its own process: started and stopped whole
        started = time.perf_counter()
        ros = run_on_ros(instructions, world, transport="ros1")
        return {"total_s": time.perf_counter() - started, "run_s": ros.summary["wall_time_s"],
                "stop_s": ros.shutdown_s, "outcome": str(ros.summary["outcome"]), "sim_s": ros.summary["sim_time_s"]}
    began = time.perf_counter()
    launcher = Launcher(instructions, world, transport=transport)
    launcher.start()
    ready = time.perf_counter() - began
    ros = launcher.run(300.0)
    return {"start_s": ready, "run_s": ros.summary["wall_time_s"], "stop_s": ros.shutdown_s,
            "total_s": time.perf_counter() - began, "outcome": str(ros.summary["outcome"]), "sim_s": ros.summary["sim_time_s"]}


def ros1_figures(python: str) -> dict:
    """Latency and the mission on ROS 1, measured by `python` (one that imports rospy) on a master of its own."""
    from nlgraph.ros.launch import ros1_master

    with ros1_master() as uri:
        environment = {**os.environ, "ROS_MASTER_URI": uri, "ROS_HOSTNAME": "127.0.0.1"}
        out = subprocess.run([python, __file__, "ros1-figures"], env=environment, capture_output=True, text=True)
    if out.returncode != 0:
        return {"why": out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"}
    return json.loads(out.stdout.strip().splitlines()[-1])


def _ros1_python(argv: list[str]) -> str | None:
    if "--ros1-python" in argv:
        return argv[argv.index("--ros1-python") + 1]
    for candidate in (ROOT / ".venv-ros1" / "bin" / "python", Path(sys.executable)):
        if candidate.exists() and subprocess.run([str(candidate), "-c", "import rospy"], capture_output=True).returncode == 0:
            return str(candidate)
    return None


def _cell(figures: dict, key: str, unit: str = "") -> str:
    value = figures.get(key)
    return f"{value:.3f}{unit}" if isinstance(value, float) else "-"


def main(argv: list[str]) -> None:
    if argv[:1] == ["echo"]:  # the echo node of a two-process round trip
        from nlgraph.ros import open_link

        link = open_link(argv[1], "bench_echo")
        _echo(link)
        threading.Event().wait()
        return
    if argv[:1] == ["ros1-figures"]:  # under ROS 1's Python, on the master the caller started
        print(json.dumps({"latency": latency("ros1", 2), "mission": mission("ros1")}))
        return
    rows: list[tuple[str, dict, dict]] = [("in-process bus", latency_bus(), mission("bus"))]
    try:
        import rclpy  # noqa: F401

        rows.append(("ROS 2, one process", latency("ros2", 1), {}))
        rows.append(("ROS 2, two processes", latency("ros2", 2), mission("ros2")))
    except ImportError:
        rows.append(("ROS 2", {"why": "pip install 'nlgraph[ros2]'"}, {}))
    python = _ros1_python(argv)
    if python is None:
        rows.append(("ROS 1", {"why": "no Python here imports rospy (docs/ros.md)"}, {}))
    else:
        figures = ros1_figures(python)
        rows.append(("ROS 1, two processes", figures.get("latency", figures), figures.get("mission", {})))
    print(f"ros:     {'transport':22s} {'round trip p50':>15s} {'p99':>9s} {'lost':>5s}   table 6.1 "
          f"{'start':>7s} {'run':>7s} {'stop':>7s} {'total':>7s}  outcome")
    for name, lat, run in rows:
        if "why" in lat:
            print(f"ros:     {name:22s} not measured: {lat['why']}")
            continue
        print(f"ros:     {name:22s} {_cell(lat, 'p50_ms', ' ms'):>15s} {_cell(lat, 'p99_ms', ' ms'):>9s} "
              f"{lat.get('lost', 0):5d}             {_cell(run, 'start_s'):>7s} {_cell(run, 'run_s'):>7s} "
              f"{_cell(run, 'stop_s'):>7s} {_cell(run, 'total_s'):>7s}  {run.get('outcome', '')}")
    print(f"ros:     (round trips: {MESSAGES} messages at {1 / PERIOD:.0f} Hz to an echo node; table 6.1 simulates "
          "11 s: the in-process run as fast as it goes, ROS runs at real time, as a rover would)")


if __name__ == "__main__":
    main(sys.argv[1:])
