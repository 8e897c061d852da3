"""`nlgraph run` and `nlgraph worlds`."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from nlgraph.data import data_path
from nlgraph.diagnostics import CompileError, Source, has_errors, render

DEFAULT_MISSION = "table_6_7_maze1_path3.txt"  # thesis table 6.7: maze 1, path 3
EXIT_NOT_COMPLETED = 3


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


def _load_world(name: str):
    from nlgraph.cli import UsageError
    from nlgraph.sim.world import load_world

    try:
        return load_world(name), None
    except CompileError as error:
        return None, "\n".join(render(d, None) for d in error.diagnostics)
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"{name}: cannot read world file ({exc})") from None


def cmd_run(args) -> int:
    from nlgraph.cli import UsageError, _print_diagnostics, check_file
    from nlgraph.sim.loop import simulate

    if args.max_time <= 0:
        raise UsageError("--max-time must be greater than zero")
    built_in = args.file is None
    if built_in:
        args.file = str(data_path("corpus", DEFAULT_MISSION))
    title = f"thesis table 6.7 (maze 1, path 3): {DEFAULT_MISSION}" if built_in else Path(args.file).name
    name, source, compiled, diagnostics = check_file(args.file, args)
    if built_in:
        name = f"{DEFAULT_MISSION} (built in: thesis table 6.7, maze 1, path 3)"
    if has_errors(diagnostics) or compiled is None:
        _print_diagnostics(diagnostics, source or Source(name, ""), sys.stderr)
        return 1
    if args.format == "text" and not built_in:
        _print_diagnostics(diagnostics, source, sys.stderr)  # warnings: the run goes ahead
    world_name = args.world or compiled.program.world or "open"
    world, problem = _load_world(world_name)
    if world is None:
        print(problem, file=sys.stderr)
        return 1
    trace_file = None
    if args.trace:
        try:  # fail before a long run, not after it
            trace_file = open(args.trace, "w", encoding="utf-8")
        except OSError as exc:
            raise UsageError(f"{args.trace}: cannot write ({exc.strerror or exc})") from None
    started = time.perf_counter()
    result = simulate(compiled.instructions, world, seed=args.seed, max_time=args.max_time,
                      record_trace=args.trace is not None, progress=_progress(sys.stderr) if args.format == "text" else None)
    wall = time.perf_counter() - started
    summary = dict(result.summary)
    summary["mission"] = name
    summary["wall_time_s"] = round(wall, 4)
    summary["real_time_factor"] = round(summary["sim_time_s"] / wall, 1) if wall > 0 else None
    if trace_file is not None:
        with trace_file:
            for record in result.trace:
                trace_file.write(json.dumps(_with_text(record, compiled.instructions)) + "\n")
    if args.plot:
        from nlgraph.sim.plot import plot_run, save_png

        if not save_png(plot_run(world, result.path, result.starts, summary, title), args.plot):
            raise UsageError(f"{args.plot}: cannot write the PNG (the name must end in .png)")
    if args.format == "json":
        print(json.dumps(summary, indent=2))
    else:
        if sys.stderr.isatty():
            sys.stderr.write("\r" + " " * 60 + "\r")
        _print_summary(summary, compiled.instructions, world)
    return 0 if summary["outcome"] == "completed" else EXIT_NOT_COMPLETED


def _with_text(record: dict, instructions: list[dict]) -> dict:
    inst = record.get("inst")
    if isinstance(inst, int) and 0 <= inst < len(instructions) and record["event"] != "instruction_end":
        source = instructions[inst].get("source") or {}
        return {**record, "line": source.get("line"), "text": source.get("text")}
    return record


def _print_summary(summary: dict, instructions: list[dict], world) -> None:
    pose = summary["final_pose"]
    print(f"mission   {summary['mission']}")
    print(f"world     {world.name}: {world.description.splitlines()[0] if world.description else ''}")
    print(f"outcome   {summary['outcome']} after {summary['sim_time_s']:.2f} s simulated "
          f"({summary['wall_time_s']:.2f} s wall, {summary['real_time_factor']}x real time), seed {summary['seed']}")
    stop = summary.get("safety_stop")
    if stop:
        text = (instructions[stop["inst"]].get("source") or {}).get("text", "") if 0 <= stop["inst"] < len(instructions) else ""
        print(f"safety    stopped {stop['distance_in']:.1f} in from an obstacle ({stop['sensor']} sensor) during "
              f"instruction {stop['inst']}: {text!r}")
    if "collision_inst" in summary:
        inst = summary["collision_inst"]
        text = (instructions[inst].get("source") or {}).get("text", "") if 0 <= inst < len(instructions) else ""
        print(f"collision during instruction {inst}: {text!r}")
    print(f"rover     ended at ({pose['x_in']:.1f}, {pose['y_in']:.1f}) in, heading {pose['heading_deg']:.1f}°, "
          f"after {summary['path_length_in']:.1f} in; closest approach {summary['min_clearance_in']:.1f} in")
    print(f"contacts  {summary['collisions']} collisions, {summary['safety_stops']} safety stops")
    print(f"camera    ball seen: {'yes' if summary['ball_seen'] else 'no'}"
          f" (at the end: {'yes' if summary['ball_seen_at_end'] else 'no'})")
    print(f"goal      {'reached' if summary['goal_reached'] else 'not reached'}; "
          f"{summary['instructions_executed']} instruction{'s' * (summary['instructions_executed'] != 1)} executed")


def cmd_worlds(args) -> int:
    from nlgraph.sim.world import builtin_worlds, load_world

    for name in builtin_worlds():
        world = load_world(name)
        print(f"{name:10s} {' '.join(world.description.split())}")
    return 0


def add_commands(sub, lexicon_option) -> None:
    run = sub.add_parser("run", help="run a mission on the simulated rover (default: thesis maze 1, path 3)")
    run.add_argument("file", nargs="?", metavar="FILE", help="mission file (- for stdin); none runs a thesis mission")
    run.add_argument("--world", metavar="NAME|PATH", help="built-in world name or world file (default: the "
                     "mission's `# world:` line, else open)")
    run.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    run.add_argument("--max-time", type=float, default=300.0, metavar="S", help="simulated seconds before timeout")
    run.add_argument("--trace", metavar="OUT.jsonl", help="write the trace (instructions, sensors, poses, safety)")
    run.add_argument("--plot", metavar="OUT.png", help="write a top-down picture of the path")
    run.add_argument("--format", choices=["text", "json"], default="text")
    lexicon_option(run)
    run.set_defaults(func=cmd_run)

    worlds = sub.add_parser("worlds", help="list the built-in worlds")
    worlds.set_defaults(func=cmd_worlds)
