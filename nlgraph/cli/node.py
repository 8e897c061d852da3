"""`nlgraph node NAME --ros2|--ros1`: one of the thesis's nodes alone on real ROS, for a real rover
(or the sim robot, `nlgraph node sim`, standing in for one). `nlgraph run --ros2` starts them all."""

from __future__ import annotations

import json
import sys

from nlgraph.cli.common import UsageError, check_file, lexicon_option, print_diagnostics
from nlgraph.cli.run import EXIT_NOT_COMPLETED, MAX_SIM_TIME, check_seed_and_max_time, load_world_or_problem
from nlgraph.instruction import source_of
from nlgraph.kinds import NODES, Outcome

NODE_NAMES = (*NODES, "sim")


def _instructions(args) -> list:
    if args.mission:
        result = check_file(args.mission, args)
        mission = result.mission()
        print_diagnostics(result.diagnostics, result.shown_source(), sys.stderr)
        if mission is None:
            raise UsageError(f"{args.mission}: the mission does not compile (errors above)")
        return list(mission.instructions)
    if args.instructions:
        try:
            with open(args.instructions, encoding="utf-8") as stream:
                loaded = json.load(stream)
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise UsageError(f"{args.instructions}: cannot read the instruction array ({exc.__class__.__name__})") from None
        from nlgraph.kinds import Severity
        from nlgraph.verify import verify_instructions

        problems = [d for d in verify_instructions(loaded) if d.severity == Severity.ERROR]
        if problems:
            raise UsageError(f"{args.instructions}: not a valid instruction array: {problems[0].message} "
                             "(nlgraph check --instructions shows every problem)")
        return loaded
    raise UsageError("the message broker runs a mission: give --mission FILE or --instructions FILE.json")


def _sim(args) -> int:
    """The sim robot alone: publishes the robot's topics and /clock at --rate, obeys /cmd_vel, and
    its clock waits for a node whose heartbeat lags (as under `nlgraph run --ros2`)."""
    import queue

    from nlgraph.ros.launch import ros_environment
    from nlgraph.ros.simnode import Heartbeats, Pace, SimRobot
    from nlgraph.sim.loop import CONTROL_EVERY

    world, problem = load_world_or_problem(args.world)
    if world is None:
        print(problem, file=sys.stderr)
        return 1
    ros_environment()
    link = _open(args, "sim")
    robot = SimRobot(world, link, args.seed)
    print(f"sim robot in {world.name} at {args.rate:g}x real time; Ctrl-C stops it", file=sys.stderr)
    if world.turning_radius:  # (`nlgraph run` turns in arcs there; a ROS robot pivots, and says so)
        print(f"note: {world.name} is drawn for a rover whose turns are arcs of {world.turning_radius:g} in (its "
              "`rover:` line); this robot turns in place", file=sys.stderr)
    pace = Pace(args.rate)
    beats: queue.SimpleQueue = queue.SimpleQueue()  # (the link's thread puts, this loop takes)
    heartbeats = Heartbeats(NODES)  # the nodes' own run: whichever beats on this domain

    def drain() -> None:
        while not beats.empty():
            heartbeats.heard(beats.get_nowait(), robot.now)

    link.subscribe_json("heartbeat", beats.put)
    try:
        while robot.now < args.max_time:
            robot.step()
            if robot.step_count % CONTROL_EVERY == 0:  # as the launcher's robot: wait for a lagging node
                drain()
                heartbeats.hold(robot.now, drain)
            pace.wait(robot.now)
    finally:
        link.close()
    return 0


def _open(args, name: str):
    from nlgraph.ros import open_link

    try:
        return open_link(_transport(args), name)
    except ConnectionError as error:
        raise UsageError(str(error)) from None


def _transport(args) -> str:
    return "ros1" if args.ros1 else "ros2"


def run(args) -> int:
    if not (args.ros2 or args.ros1):
        raise UsageError("say which middleware: --ros2 or --ros1 (the in-process nodes run inside `nlgraph run`)")
    if not 0.1 <= args.rate <= 4:
        raise UsageError("--rate must be from 0.1 to 4")
    check_seed_and_max_time(args)
    from nlgraph.ros import require

    require(_transport(args))
    if args.name == "sim":
        return _sim(args)
    from nlgraph.ros import TRANSPORTS
    from nlgraph.ros.launch import ros_environment
    from nlgraph.ros.runner import NodeRunner

    instructions = _instructions(args) if args.name == "message_broker" else []
    ros_environment()
    link = _open(args, args.name)
    runner = NodeRunner(args.name, link, args.run_id, instructions, sim_time=args.use_sim_time)
    print(f"{args.name} node on {TRANSPORTS[_transport(args)]} ({'sim time from /clock' if args.use_sim_time else 'wall clock'}); "
          "Ctrl-C stops it", file=sys.stderr)
    if args.name == "message_broker":
        runner.report = lambda event: _report(event, instructions)
        runner.exit_when_done = True
        print("waiting for the other six nodes …", file=sys.stderr)
    try:
        runner.run()
    finally:
        link.close()
    if args.name == "message_broker":
        outcome = runner.node.outcome
        print(f"outcome   {outcome or 'interrupted'} after {runner.node.executed} instructions")
        return 0 if outcome == Outcome.COMPLETED else EXIT_NOT_COMPLETED
    return 0


def _report(event, instructions) -> None:
    """The broker's progress, a line per instruction started and per stop."""
    if event.kind == "start" and 0 <= event.inst < len(instructions):
        text = source_of(instructions[event.inst]).get("text", "")
        print(f"{event.time:8.2f} s  instruction {event.inst:3d}  {text}", flush=True)
    elif event.kind in ("safety_stop", "finished") and event.detail:
        print(f"{event.time:8.2f} s  {event.kind}: {event.detail}", flush=True)


def register(sub) -> None:
    parser = sub.add_parser("node", help="run one of the thesis's nodes alone on ROS 2 or ROS 1 (for a real rover; docs/ros.md)")
    parser.add_argument("name", choices=NODE_NAMES, help="the node (sim: the simulated rover as a robot)")
    middleware = parser.add_mutually_exclusive_group()
    middleware.add_argument("--ros2", action="store_true", help="on ROS 2 (needs nlgraph[ros2])")
    middleware.add_argument("--ros1", action="store_true", help="on ROS 1 (ROS_MASTER_URI names the master; docs/ros.md)")
    parser.add_argument("--mission", metavar="FILE", help="message_broker: the mission to run")
    parser.add_argument("--instructions", metavar="FILE.json", help="message_broker: an instruction array instead")
    parser.add_argument("--use-sim-time", action="store_true", help="follow /clock (with `nlgraph node sim`), not the wall clock")
    parser.add_argument("--run-id", default="", help="only hear heartbeats of nodes started with the same id")
    parser.add_argument("--world", default="maze1", help="sim: the world (default maze1)")
    parser.add_argument("--seed", type=int, default=0, help="sim: the noise seed")
    parser.add_argument("--rate", type=float, default=1.0, help="sim: robot seconds per wall second (default 1)")
    parser.add_argument("--max-time", type=float, default=MAX_SIM_TIME, help="sim: stop after this many robot seconds")
    lexicon_option(parser)
    parser.set_defaults(func=run, format="text")
