"""The success matrix, one command: `python bench/success.py [--seeds N] [--mazes N] [--jobs N]`.

Every thesis mission in its world and in variants nobody shaped for it (corridors 25 % narrower
and wider, wall ends jittered; in the mazes the rover also set down 5-15° askew), over N seeds; and
table 6.7's follow-the-maze mission in generated perfect mazes (5 x 5 cells) of four corridor
widths (36, 48, 54 and 60 in) and ones of each width set down askew, as written, as the bare
`while the camera can not see the orange ball, follow the maze`, and as `follow the left wall` and
`follow the right wall` until the camera sees the ball. A mission runs on the rover it was written
for, as `nlgraph run` drives it (table 6.3's `# turning-radius: 10`: the thesis's car, whose turns
are arcs, section 5.2), and such a mission again on the default rover, turning in place. A run
succeeds when it does what its text asks for (the thesis's own measure) with no collision. Prints the table and writes it to
bench/results/success_matrix.md. Target: >= 98 % success and 0 collisions everywhere.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.sim.generate import maze, to_world, variant  # noqa: E402
from nlgraph.sim.loop import simulate  # noqa: E402
from nlgraph.sim.physics import RoverSpec  # noqa: E402
from nlgraph.sim.world import load_world  # noqa: E402

# mission -> (its world, what its text asks for: summary keys that must hold)
MISSIONS = {
    "section_6_2_collision": ("open", {"outcome": "safety_stop", "collisions": 0}),
    "table_4_1_avoid": ("open", {"outcome": "completed"}),
    "table_4_2_turn_left": ("open", {"outcome": "completed"}),
    "table_4_2_can_turn_left": ("open", {"outcome": "completed"}),
    "table_6_1_basic": ("open", {"outcome": "completed"}),
    "table_6_2_complex1": ("open", {"outcome": "completed"}),
    "table_6_3_complex2": ("obstacle", {"outcome": "completed", "goal_reached": True}),
    "table_6_4_world1": ("world1", {"outcome": "completed", "ball_seen_at_end": True}),
    "table_6_5_maze1_path1": ("maze1", {"outcome": "completed", "goal_reached": True}),
    "table_6_6_maze1_path2": ("maze1", {"outcome": "completed", "goal_reached": True}),
    "table_6_7_maze1_path3": ("maze1", {"outcome": "completed", "ball_seen_at_end": True}),
    "table_6_8_maze2_path1": ("maze2", {"outcome": "completed", "ball_seen_at_end": True}),
    "table_6_9_maze2_path2": ("maze2", {"outcome": "completed", "goal_reached": True}),
}
IN_PLACE = "turning in place (--turning-radius 0)"  # the row for a mission written for arcs, on the default rover
VARIANTS = [("as shipped", 1.0, 0.0), ("corridors x0.75", 0.75, 0.0), ("corridors x1.25", 1.25, 0.0),
            ("walls jittered 2 in", 1.0, 2.0)]
ASKEW = "set down askew (5-15°)"  # the column of the maze worlds with the rover's start turned


def askew(seed: int) -> float:
    """Degrees the start is turned by in the askew column: 5, 10 or 15, either way, by seed."""
    return (5.0 + 5.0 * (seed % 3)) * (1.0 if seed % 2 == 0 else -1.0)

# the narrowest, the thesis's and the widest the issue names, and 54 in: there a rover holding 20 in
# from its wall runs beside the middle of a dead end, where the ball is, and once drove on at it
MAZE_WIDTHS = (36.0, 48.0, 54.0, 60.0)
MIXED = (36.0, 60.0)  # a maze whose corridors are of several widths in this range
MAZE_MISSION = "table_6_7_maze1_path3"
# missions written here rather than taken from the thesis: no pan, no measurement first, so each
# macro sets itself up; the wall followers keep one hand on the wall (the right hand is the other rule)
WRITTEN = {
    "follow the maze alone": "while the camera can not see the orange ball, follow the maze\nstop\n",
    "follow the left wall until the ball": "follow the left wall until the camera sees the orange ball\nstop\n",
    "follow the right wall until the ball": "until the camera sees the orange ball, follow the right wall\nstop\n",
}


def _compiled(name: str):
    text = WRITTEN.get(name) or (ROOT / "corpus" / f"{name}.txt").read_text(encoding="utf-8")
    compiled = compile_mission(text, name)
    assert compiled.ok, name
    return compiled


def _instructions(name: str) -> list[dict]:
    return _compiled(name).instructions


def _written_for(name: str, world: str) -> float:
    """The turning radius of the rover the mission was written for (its `# turning-radius:` line),
    else of the one its world was drawn for (`rover:`), as `nlgraph run` drives it; 0 turns in place."""
    program = _compiled(name).program
    if program.turning_radius is not None:
        return program.turning_radius
    return 0.0 if program.pivots else load_world(world).turning_radius or 0.0


def _world(spec: tuple):
    kind, turn = spec[0], spec[-1]
    if kind == "variant":
        _, base, scale, jitter, seed, _ = spec
        world = load_world(base) if (scale, jitter) == (1.0, 0.0) else to_world(variant(load_world(base), scale, jitter, seed))
    else:
        _, width, seed, _ = spec
        narrowest, widest = width if isinstance(width, tuple) else (width, None)  # (a range: several widths)
        world = to_world(maze(5, 5, narrowest, seed, widest=widest))
    return dataclasses.replace(world, start=dataclasses.replace(world.start, heading=world.start.heading + turn))


def run_one(job: tuple) -> tuple:
    """(row label, column label, success, collision, summary): one simulation."""
    row, column, mission, world_spec, seed, wanted, radius = job
    summary = simulate(_instructions(mission), _world(world_spec), seed=seed, spec=RoverSpec(turning_radius=radius),
                       record_trace=False).summary
    ok = summary["collisions"] == 0 and all(summary[k] == v for k, v in wanted.items())
    return row, column, ok, summary["collisions"] > 0, summary


def jobs(seeds: int, mazes: int) -> list[tuple]:
    out = []
    for mission, (world, wanted) in MISSIONS.items():
        radius = _written_for(mission, world)
        columns = [(label, (world, scale, jitter)) for label, scale, jitter in VARIANTS
                   if world != "open" or label == "as shipped"]  # an open room has no corridors to vary
        if world == "maze1":  # the ball where nobody placed it for the camera: the end of the last leg
            columns.append(("ball at the leg's end", ("maze1_end", 1.0, 0.0)))
        for label, (base, scale, jitter) in columns:
            for seed in range(seeds):
                out.append((mission, label, mission, ("variant", base, scale, jitter, seed, 0.0), seed, wanted, radius))
                if radius:  # and on the default rover, whose turns pivot in place
                    out.append((f"{mission} {IN_PLACE}", label, mission, ("variant", base, scale, jitter, seed, 0.0),
                                seed, wanted, 0.0))
        for seed in range(seeds if world in ("maze1", "maze2") else 0):
            out.append((mission, ASKEW, mission, ("variant", world, 1.0, 0.0, seed, askew(seed)), seed, wanted, radius))
            if radius:
                out.append((f"{mission} {IN_PLACE}", ASKEW, mission, ("variant", world, 1.0, 0.0, seed, askew(seed)),
                            seed, wanted, 0.0))
    for mission in (MAZE_MISSION, *WRITTEN):
        for width in MAZE_WIDTHS:
            for k in range(mazes):
                out.append((f"{mission} in generated 5x5 mazes", f"corridors {width:g} in", mission,
                            ("maze", width, 1000 + k, 0.0), k, MISSIONS[MAZE_MISSION][1], 0.0))
        for k in range(mazes):  # each column and row of cells its own width, in one maze
            out.append((f"{mission} in generated 5x5 mazes", f"corridors {MIXED[0]:g}-{MIXED[1]:g} in, mixed",
                        mission, ("maze", MIXED, 3000 + k, 0.0), k, MISSIONS[MAZE_MISSION][1], 0.0))
        for k in range(mazes):  # each width with each slant (askew(k) by k % 6): it matters most where narrowest
            width = MAZE_WIDTHS[(k // 3) % len(MAZE_WIDTHS)]
            out.append((f"{mission} in generated 5x5 mazes", ASKEW, mission, ("maze", width, 2000 + k, askew(k)), k,
                        MISSIONS[MAZE_MISSION][1], 0.0))
    return out


def table(results: list[tuple]) -> str:
    rows: dict[str, dict[str, list[int]]] = {}
    columns: list[str] = []
    for row, column, ok, collided, _ in results:
        cell = rows.setdefault(row, {}).setdefault(column, [0, 0, 0])
        cell[0] += ok
        cell[1] += 1
        cell[2] += collided
        if column not in columns:
            columns.append(column)
    lines = ["| mission | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]
    for row, cells in rows.items():
        shown = []
        for column in columns:
            if column in cells:
                ok, n, hits = cells[column]
                shown.append(f"{ok}/{n}" + (f" ({hits} collisions)" if hits else ""))
            else:
                shown.append("–")
        lines.append(f"| {row} | " + " | ".join(shown) + " |")
    total = len(results)
    good = sum(r[2] for r in results)
    hits = sum(r[3] for r in results)
    as_written = [r for r in results if IN_PLACE not in r[0]]
    lines.append("")
    lines.append(f"**{good}/{total} runs succeed ({100 * good / total:.1f} %), {hits} with a collision** "
                 "(target: >= 98 % and 0); each mission on the rover it was written for (its `# turning-radius:` "
                 f"line, as `nlgraph run` drives it) alone, {sum(r[2] for r in as_written)}/{len(as_written)}.")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--mazes", type=int, default=20, help="generated mazes per corridor width")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", default=str(ROOT / "bench" / "results" / "success_matrix.md"))
    args = parser.parse_args()
    work = jobs(args.seeds, args.mazes)
    started = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        results = list(pool.map(run_one, work, chunksize=4))
    text = table(results)
    seconds = time.perf_counter() - started
    print(text)
    print(f"{len(work)} runs in {seconds:.0f} s on {args.jobs} processes")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(f"# Success matrix\n\n`python bench/success.py --seeds {args.seeds} --mazes {args.mazes}`"
                              f" ({len(work)} runs, {seconds:.0f} s)\n\n" + text, encoding="utf-8")


if __name__ == "__main__":
    main()
