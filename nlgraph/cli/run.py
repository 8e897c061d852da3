"""`nlgraph run`: a mission on the simulated rover; one summary, optional trace, plot, recording
and video (or many runs: nlgraph/cli/batch.py)."""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from nlgraph.cli import recordings
from nlgraph.cli.common import (Mission, UsageError, check_file, lexicon_option, print_diagnostics, world_of_line,
                                write_output)
from nlgraph.data import data_path
from nlgraph.diagnostics import CompileError, render
from nlgraph.instruction import InstructionLike, source_of
from nlgraph.kinds import Outcome
from nlgraph.vocabulary import MAX_TURNING_RADIUS

DEFAULT_MISSION = "table_6_7_maze1_path3.txt"  # thesis table 6.7: maze 1, path 3
EXIT_NOT_COMPLETED = 3
MAX_SEED = 2**32 - 1
MAX_SIM_TIME = 24 * 3600.0


def _progress(stream):
    """A one-line progress report on a terminal: how far the run has got, against its time limit
    (a mission usually ends well before the limit, so there is no bar to fill)."""
    if not stream.isatty():
        return None
    spinner = "|/-\\"

    def show(now: float, total: float) -> None:
        stream.write(f"\r  simulating {spinner[int(now * 2) % 4]} {now:6.1f} s simulated (limit {total:.0f} s)")
        stream.flush()

    return show


def _world_name(args, directive: str | None, mission_path: str) -> str:
    """The world to run in: --world as given (any path), else the mission's `# world:` line
    (check_file has reported a line that names no world), else the open room."""
    if args.world:
        return args.world
    try:
        return world_of_line(directive, mission_path) if directive else "open"
    except ValueError as problem:  # (the file went away since)
        raise UsageError(f"{mission_path}: {problem}") from None


def load_world_or_problem(name: str):
    from nlgraph.sim.world import load_world

    try:
        return load_world(name), None
    except CompileError as error:
        return None, "\n".join(render(d, None) for d in error.diagnostics)
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{name}: cannot read world file ({exc.__class__.__name__})") from None


def _batch(args, mission: Mission, path: str) -> int:
    from nlgraph.cli.batch import parse_seeds, run_batch

    if args.trace or args.plot:
        raise UsageError("--trace and --plot record one run; leave them out with --seeds/--worlds")
    seeds = parse_seeds(args.seeds) if args.seeds is not None else [args.seed]
    names = args.worlds or [_world_name(args, mission.world, path)]
    worlds = []
    for name in names:
        world, problem = load_world_or_problem(name)
        if world is None:
            print(problem, file=sys.stderr)
            return 1
        worlds.append(world)
    runs = [(world, rover_of(args, mission.turning_radius, mission.pivots, world.turning_radius)) for world in worlds]
    return run_batch(mission.instructions, runs, seeds, args.max_time, args.jobs, args.format == "json",
                     sys.stderr if args.format == "text" else None)


TURNS_FROM = {"option": "--turning-radius", "mission": "the mission's `# turning-radius:` line",
              "world": "the world's `rover:` line, the rover it was drawn for"}


def turns_from(args, written_for: float | None, pivots, drawn_for: float | None) -> str | None:
    """Which says the turns are arcs (a key of TURNS_FROM), or None when they pivot in place."""
    if args.turning_radius is not None:
        return "option" if args.turning_radius else None
    if written_for is not None:
        return "mission" if written_for else None
    return "world" if drawn_for and not pivots else None


def rover_of(args, written_for: float | None = None, pivots=(), drawn_for: float | None = None):
    """The rover the run drives: with arcs for turns of --turning-radius if given, else of the
    mission's `# turning-radius:` line (the rover it was written for), else of the world's `rover:`
    line (the rover it was drawn for) unless the mission says a turn is in place, else turning
    in place."""
    from nlgraph.sim.physics import RoverSpec

    radius = args.turning_radius
    if radius is not None and not (math.isfinite(radius) and 0 <= radius <= MAX_TURNING_RADIUS):
        raise UsageError(f"--turning-radius must be a number of inches from 0 (turn in place) to {MAX_TURNING_RADIUS:g}")
    if radius and pivots:
        raise UsageError(f"line {pivots[0].line} says a turn is `in place`, and --turning-radius {radius:g} turns in "
                         "arcs: leave --turning-radius out (the rover pivots), or the words")
    source = turns_from(args, written_for, pivots, drawn_for)
    chosen = {"option": radius, "mission": written_for, "world": drawn_for}.get(source or "")
    return RoverSpec(turning_radius=chosen or 0.0)


def check_seed_and_max_time(args) -> None:
    if not 0 <= args.seed <= MAX_SEED:
        raise UsageError(f"--seed must be a whole number from 0 to {MAX_SEED}")
    if args.max_time is not None and not (math.isfinite(args.max_time) and 0 < args.max_time <= MAX_SIM_TIME):
        raise UsageError(f"--max-time must be a number of seconds greater than 0 and at most {MAX_SIM_TIME:g}")


def _check_arguments(args) -> None:
    if args.seed is not None and args.seeds is not None:
        raise UsageError("--seed is one run's seed: with --seeds, give every seed there (--seeds 3 for one)")
    if args.world and args.worlds:
        raise UsageError("--world names one run's world: with --worlds, name every world there")
    args.seed = recordings.given_or(args.seed, 0)
    check_seed_and_max_time(args)
    if not 1 <= args.jobs <= 64:  # also for one run: a wrong option is never ignored in silence
        raise UsageError("--jobs must be from 1 to 64")
    rover_of(args)
    if args.plot and Path(args.plot).suffix.lower() != ".png":
        raise UsageError(f"{args.plot}: the plot is a PNG picture; give a name ending in .png")
    for out in (args.trace, args.plot):
        if out:  # fail before a long run, not after it; the file itself is only written at the end
            folder = Path(out).parent
            if not folder.is_dir() or not os.access(folder, os.W_OK) or Path(out).is_dir():
                raise UsageError(f"{out}: cannot write there")
    if args.ros2 or args.ros1:
        _check_ros_arguments(args)
    else:
        recordings.check_options(args)


def _check_ros_arguments(args) -> None:
    clashing = [o for o, v in (("--trace", args.trace), ("--seeds", args.seeds), ("--worlds", args.worlds),
                               ("--live", args.live), ("--video", args.video), ("--gif", args.gif),
                               ("--turning-radius", args.turning_radius)) if v]
    if clashing:
        raise UsageError(f"--ros2/--ros1 run one mission on real middleware; leave out {', '.join(clashing)} "
                         "(record the in-process run for those)")
    if args.port is not None:
        raise UsageError("--port is the --live view's, which a ROS run does not serve: leave --port out")
    if not 0.1 <= recordings.given_or(args.rate, recordings.RATE) <= 4:
        raise UsageError("--rate with --ros2/--ros1 must be from 0.1 to 4 (the watchdog's bounds are in robot time)")
    if args.record:
        if args.ros1:
            recordings.writable(args.record, (".bag",), "on ROS 1 a recording is a rosbag (.bag)")
        else:
            recordings.writable(args.record, (".mcap",), "on ROS 2 a recording is an MCAP file (.mcap)")
        if args.ros1 and shutil.which("rosbag") is None:
            raise UsageError("recording on ROS 1 needs rosbag: apt-get install python3-rosbag (docs/ros.md)")


def run(args) -> int:
    from nlgraph.sim.loop import simulate

    _check_arguments(args)
    built_in = args.file is None
    path = str(data_path("corpus", DEFAULT_MISSION)) if built_in else args.file
    title = f"thesis table 6.7 (maze 1, path 3): {DEFAULT_MISSION}" if built_in else Path(path).name
    result = check_file(path, args)
    name = f"{DEFAULT_MISSION} (built in: thesis table 6.7, maze 1, path 3)" if built_in else result.name
    mission = result.mission()
    if mission is None:
        print_diagnostics(result.diagnostics, result.shown_source(), sys.stderr)
        return 1
    if args.format == "text" and not built_in:
        print_diagnostics(result.diagnostics, result.shown_source(), sys.stderr)  # warnings: the run goes ahead
    if args.seeds is not None or args.worlds:
        return _batch(args, mission, path)
    world, problem = load_world_or_problem(_world_name(args, mission.world, path))
    if world is None:
        print(problem, file=sys.stderr)
        return 1
    instructions = mission.instructions
    source = turns_from(args, mission.turning_radius, mission.pivots, world.turning_radius)
    if args.ros2 or args.ros1:
        if source is not None:
            written = mission.turning_radius if source == "mission" else world.turning_radius
            what = f"{name}: this mission is written" if source == "mission" else f"{world.name}: this world is drawn"
            raise UsageError(f"{what} for turns as arcs ({TURNS_FROM[source]}: {written:g} in), which the ROS runs "
                             "do not drive (their robot pivots in place); add --turning-radius 0 to run it so")
        return _finish(args, _on_ros(args, instructions, world), instructions, world, name, title, None)
    observer = recordings.observer_for(args, mission.compiled.source.text, sys.stderr)
    started = time.perf_counter()
    rover = rover_of(args, mission.turning_radius, mission.pivots, world.turning_radius)
    outcome = simulate(instructions, world, seed=args.seed, max_time=args.max_time, spec=rover,
                       record_trace=args.trace is not None,
                       progress=_progress(sys.stderr) if args.format == "text" and not args.live else None,
                       observer=observer)
    wall = time.perf_counter() - started
    recordings.write_files(args, observer)
    summary = dict(outcome.summary)
    summary["wall_time_s"] = round(wall, 4)
    if rover.turning_radius:
        summary["turning_radius_in"] = rover.turning_radius
        summary["turning_radius_from"] = source
    if args.trace:
        write_output("".join(json.dumps(_with_text(r, instructions)) + "\n" for r in outcome.trace), args.trace)
    outcome.summary = summary
    return _finish(args, outcome, instructions, world, name, title, observer)


def _on_ros(args, instructions, world):
    """The run with every node in its own process on ROS 2 or ROS 1 (nlgraph/ros), summed up the same way."""
    from nlgraph.ros import TRANSPORTS, require
    from nlgraph.ros.launch import LaunchError, run_on_ros
    from nlgraph.sim.loop import SimResult

    transport = "ros1" if args.ros1 else "ros2"
    shown = TRANSPORTS[transport]
    require(transport)
    rate = recordings.given_or(args.rate, recordings.RATE)
    if args.format == "text":
        print(f"starting the seven nodes on {shown} (each its own process) and the sim robot, at {rate:g}x "
              "real time …", file=sys.stderr)
    try:
        ros = run_on_ros(instructions, world, seed=args.seed, max_time=args.max_time, rate=rate,
                         transport=transport, record=str(Path(args.record).resolve()) if args.record else None)
    except LaunchError as error:
        raise UsageError(f"{shown}: {error}") from None
    return SimResult(ros.summary, [], ros.path, [])


def _finish(args, outcome, instructions, world, name: str, title: str, observer) -> int:
    """Sum the run up (plot, JSON or text) and return its exit code."""
    summary = outcome.summary
    summary["mission"] = name
    wall = summary["wall_time_s"]
    summary["real_time_factor"] = round(summary["sim_time_s"] / wall, 1) if wall > 0 else None
    if args.plot:
        from nlgraph.sim.plot import encode_png, plot_run

        write_output(encode_png(plot_run(world, outcome.path, outcome.starts, summary, title)), args.plot)
    if args.format == "json":
        print(json.dumps(summary, indent=2))
    else:
        if sys.stderr.isatty():
            sys.stderr.write("\r" + " " * 60 + "\r")
        _print_summary(summary, instructions, world)
    return 0 if summary["outcome"] == Outcome.COMPLETED else EXIT_NOT_COMPLETED


def _with_text(record: dict, instructions: Sequence[InstructionLike]) -> dict:
    inst = record.get("inst")
    if isinstance(inst, int) and 0 <= inst < len(instructions) and record["event"] != "instruction_end":
        source = source_of(instructions[inst])
        return {**record, "line": source.get("line"), "text": source.get("text")}
    return record


def _sentence(instructions: Sequence[InstructionLike], inst: int) -> str:
    """The words of the sentence that made instruction `inst` (none for an index out of the array)."""
    return source_of(instructions[inst]).get("text", "") if 0 <= inst < len(instructions) else ""


def _print_summary(summary: dict, instructions: Sequence[InstructionLike], world) -> None:
    pose = summary["final_pose"]
    print(f"mission   {summary['mission']}")
    print(f"world     {world.name}" + (f": {world.description.splitlines()[0]}" if world.description else ""))
    print(f"outcome   {summary['outcome']} after {summary['sim_time_s']:.2f} s simulated "
          f"({summary['wall_time_s']:.2f} s wall, {summary['real_time_factor']}x real time), seed {summary['seed']}")
    if summary["outcome"] == "timeout":  # (a mission may simply need longer: `wait 10 minutes`)
        print(f"timeout   the run ends at {summary['sim_time_s']:g} s simulated: give --max-time S (up to "
              f"{MAX_SIM_TIME:g}) to let it run longer")
    watchdog = summary.get("watchdog")
    if watchdog:
        print(f"watchdog  stopped the rover at {watchdog['t']:.2f} s: lost {watchdog['lost']} (docs/ros.md)")
    stop = summary.get("safety_stop")
    if stop:
        text = _sentence(instructions, stop["inst"])
        heard = ", heard earlier" if stop.get("remembered") else ""  # (out of that sensor's reach by now)
        print(f"safety    stopped {stop['distance_in']:.1f} in from an obstacle ({stop['sensor']} sensor{heard}) during "
              f"instruction {stop['inst']}: {text!r}")
    still = summary.get("still")
    if still:  # a timeout with the rover at rest: where it got stuck
        text = _sentence(instructions, still["inst"])
        print(f"still     the rover stood still from {still['since_s']:.2f} s to the end, at instruction {still['inst']}: "
              f"{text!r} (the front sensor read {still['front_in']:.1f} in, the back {still['back_in']:.1f} in)")
    echo = summary.get("echo_read")
    if echo:  # a timeout: what kept the way ahead closed, though the sensor read farther
        text = _sentence(instructions, echo["inst"])
        print(f"held      the way ahead read {echo['distance_in']:.1f} in at {echo['t']:.2f} s (the sensor: "
              f"{echo['reading_in']:.1f} in): an echo heard earlier, in the rover's path but out of the sensor's cone "
              f"now, during instruction {echo['inst']}: {text!r} ({echo['reads']} reads so in the run)")
    if "collision_inst" in summary:
        inst = summary["collision_inst"]
        text = _sentence(instructions, inst)
        print(f"collision during instruction {inst}: {text!r}")
    if summary.get("turning_radius_in"):
        print(f"turns     arcs of {summary['turning_radius_in']:g} in radius, as the thesis's car turned "
              f"({TURNS_FROM[summary['turning_radius_from']]}; --turning-radius 0 pivots in place)")
    print(f"rover     ended at ({pose['x_in']:.1f}, {pose['y_in']:.1f}) in, heading {pose['heading_deg']:.1f}°, "
          f"after {summary['path_length_in']:.1f} in; closest approach {summary['min_clearance_in']:.1f} in")
    print(f"contacts  {summary['collisions']} collisions, {summary['safety_stops']} safety stops")
    print(f"camera    ball seen: {'yes' if summary['ball_seen'] else 'no'}"
          f" (at the end: {'yes' if summary['ball_seen_at_end'] else 'no'})")
    print(f"goal      {'reached' if summary['goal_reached'] else 'not reached'}; ball "
          f"{'reached' if summary['ball_reached'] else 'not reached'} (within 36 in, facing it); "
          f"{summary['instructions_executed']} instruction{'s' * (summary['instructions_executed'] != 1)} executed")


def register(sub) -> None:
    run_parser = sub.add_parser("run", help="run a mission on the simulated rover (default: thesis maze 1, path 3)")
    run_parser.add_argument("file", nargs="?", metavar="FILE", help="mission file (- for stdin); none runs a thesis mission")
    run_parser.add_argument("--world", metavar="NAME|PATH", help="built-in world name or world file (default: the "
                            "mission's `# world:` line, else open)")
    run_parser.add_argument("--seed", type=int, help="noise seed (default 0)")
    run_parser.add_argument("--max-time", type=float, default=None, metavar="S",
                            help="simulated seconds before timeout (default 300, more in a large world: a quarter "
                                 "second per inch of wall)")
    run_parser.add_argument("--trace", metavar="OUT.jsonl", help="write the trace (instructions, sensors, poses, safety)")
    run_parser.add_argument("--plot", metavar="OUT.png", help="write a top-down picture of the path")
    run_parser.add_argument("--seeds", metavar="RANGE", help="many runs: seeds such as 0-99 or 1,4,9 (a table of outcomes)")
    run_parser.add_argument("--worlds", nargs="+", metavar="NAME|PATH", help="many runs: these worlds (each with every seed)")
    run_parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel processes for many runs")
    run_parser.add_argument("--turning-radius", type=float, metavar="IN",
                            help="turns drive an arc of this radius, as the thesis's car did (section 5.2); 0 "
                            "pivots in place (the default, unless the mission's `# turning-radius:` line says)")
    recordings.add_options(run_parser)
    middleware = run_parser.add_mutually_exclusive_group()
    middleware.add_argument("--ros2", action="store_true", help="run the thesis's nodes on ROS 2, each its own process, "
                            "with the sim as the robot, at --rate x real time (needs nlgraph[ros2]; docs/ros.md)")
    middleware.add_argument("--ros1", action="store_true", help="the same on ROS 1, on a rosmaster of the run's own "
                            "(needs Debian's python3-rospy & co.; docs/ros.md)")
    run_parser.add_argument("--format", choices=["text", "json"], default="text")
    lexicon_option(run_parser)
    run_parser.set_defaults(func=run)
