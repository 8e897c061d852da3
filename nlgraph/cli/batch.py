"""`nlgraph run mission.txt --seeds 0-99 [--worlds a.yaml b.yaml …] [--jobs N]`: many runs of one
mission at once, in parallel processes, summed up per world."""

from __future__ import annotations

from collections.abc import Sequence
import json
import re
import time
from concurrent.futures import ProcessPoolExecutor

from nlgraph.instruction import InstructionLike
from nlgraph.cli.common import UsageError

MAX_RUNS = 100_000


def parse_seeds(text: str) -> list[int]:
    """`0-99`, `3`, `1,4,9` or `0-9,20-29` → the seeds."""
    seeds: list[int] = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d{1,10})\s*(?:-\s*(\d{1,10})\s*)?", part)
        if not match:
            raise UsageError(f"--seeds takes ranges such as 0-99 or 1,4,9, not {text!r}")
        low = int(match.group(1))
        high = int(match.group(2) or low)
        if high < low or high >= 2**32:
            raise UsageError(f"--seeds range {part.strip()!r} is empty or too large")
        if len(seeds) + high - low + 1 > MAX_RUNS:
            raise UsageError(f"at most {MAX_RUNS} seeds")
        seeds.extend(range(low, high + 1))
    return seeds


def _one(job: tuple) -> tuple[str, int, dict, float]:
    from nlgraph.sim.loop import simulate

    instructions, world, seed, max_time, spec = job
    started = time.perf_counter()
    summary = simulate(instructions, world, seed=seed, max_time=max_time, spec=spec, record_trace=False).summary
    return world.name, seed, summary, time.perf_counter() - started


def run_batch(instructions: Sequence[InstructionLike], worlds: list[tuple], seeds: list[int], max_time: float | None,
              jobs: int, as_json: bool, progress_stream) -> int:
    """Every seed in every (world, the rover spec it is run with) pair."""
    work = [(instructions, world, seed, max_time, spec) for world, spec in worlds for seed in seeds]
    results = []
    started = time.perf_counter()
    with ProcessPoolExecutor(max(1, jobs)) as pool:
        for k, result in enumerate(pool.map(_one, work, chunksize=max(1, len(work) // (8 * max(1, jobs))))):
            results.append(result)
            if progress_stream is not None and progress_stream.isatty():
                progress_stream.write(f"\r  {k + 1}/{len(work)} runs")
                progress_stream.flush()
    wall = time.perf_counter() - started
    if progress_stream is not None and progress_stream.isatty():
        progress_stream.write("\r" + " " * 40 + "\r")
    rows = []
    for world, spec in worlds:
        mine = [r for r in results if r[0] == world.name]
        outcomes: dict[str, int] = {}
        for _, _, summary, _ in mine:
            outcomes[summary["outcome"]] = outcomes.get(summary["outcome"], 0) + 1
        rows.append({
            "world": world.name, "runs": len(mine), "outcomes": outcomes,
            "collisions": sum(s["collisions"] > 0 for _, _, s, _ in mine),
            "goal_reached": sum(bool(s["goal_reached"]) for _, _, s, _ in mine),
            "ball_seen_at_end": sum(bool(s["ball_seen_at_end"]) for _, _, s, _ in mine),
            "min_clearance_in": min(s["min_clearance_in"] for _, _, s, _ in mine),
            "sim_time_s": round(sum(s["sim_time_s"] for _, _, s, _ in mine), 2),
            "failed_seeds": [seed for _, seed, s, _ in mine if s["outcome"] != "completed"],
            **({"turning_radius_in": spec.turning_radius} if spec.turning_radius else {}),
        })
    failed = any(row["failed_seeds"] for row in rows)
    radii = {row.get("turning_radius_in", 0.0) for row in rows}
    radius = radii.pop() if len(radii) == 1 else 0.0  # one rover for every world: said once
    if as_json:
        out = {"runs": len(results), "wall_time_s": round(wall, 3), "jobs": jobs, "worlds": rows, "all_completed": not failed}
        print(json.dumps({**out, "turning_radius_in": radius} if radius else out, indent=2))
    else:
        print(f"{'world':24s} {'runs':>5s}  {'outcomes':34s} {'collided':>8s} {'goal':>5s} {'ball':>5s} {'closest in':>10s}")
        for row in rows:
            counts = ", ".join(f"{k} {v}" for k, v in sorted(row["outcomes"].items()))
            print(f"{row['world'][:24]:24s} {row['runs']:5d}  {counts:34s} {row['collisions']:8d} "
                  f"{row['goal_reached']:5d} {row['ball_seen_at_end']:5d} {row['min_clearance_in']:10.1f}")
            if row["failed_seeds"]:
                shown = ", ".join(map(str, row["failed_seeds"][:12])) + (" …" if len(row["failed_seeds"]) > 12 else "")
                print(f"{'':24s} not completed: seeds {shown}")
        arcs = [f"{row['world']} {row['turning_radius_in']:g} in" for row in rows if "turning_radius_in" in row]
        if arcs:
            print(f"turns: arcs ({', '.join(arcs)} radius), as the thesis's car turned (--turning-radius, the mission's "
                  "`# turning-radius:` line or the world's `rover:` line; --turning-radius 0 pivots in place)")
        total = sum(r["sim_time_s"] for r in rows)
        print(f"{len(results)} runs, {total:.0f} s simulated in {wall:.1f} s on {jobs} process"
              f"{'es' * (jobs != 1)}")
    return 3 if failed else 0

