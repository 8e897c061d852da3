"""Random walks among slanted walls, one command: `python bench/slanted.py [--rooms N] [--seeds N] [--jobs N]`.

`nlgraph worlds generate` draws walls along the axes only, as the thesis's worlds are. These rooms
are drawn here, by other rules: an octagon with corners cut at random and up to four polygons
(triangles to hexagons) turned at random angles. Three random walks run in them on the default
rover (turning in place): a wall met at a slant is where a sonar rover's narrow cone sees least
(docs/sim.md, the echo memory). Prints each walk's outcomes and the runs with a collision.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.sim.loop import simulate  # noqa: E402
from nlgraph.sim.world import parse_world  # noqa: E402

WALKS = {
    "step or turn": "repeat 40 times: if the forward distance is less than 25 inches, turn right. "
                    "otherwise, move forward 6 inches.\nstop\n",
    "drive to a wall, turn 45": "repeat 30 times: move forward until the forward distance is less than 12 inches, "
                                "turn left 45 degrees\nstop\n",
    "drive, turn 30, back up": "repeat 20 times: move forward for 3 seconds, turn right 30 degrees, "
                               "move backward for 1 second\nstop\n",
}
SIZE = 240.0
START = (120.0, 30.0)


def _polygon(x: float, y: float, radius: float, sides: int, turned: float) -> list[list[float]]:
    corners = [(x + radius * math.cos(turned + 2 * math.pi * k / sides),
                y + radius * math.sin(turned + 2 * math.pi * k / sides)) for k in range(sides)]
    return [[*corners[k], *corners[(k + 1) % sides]] for k in range(sides)]


def slanted_room(seed: int) -> str:
    """A world file's text: the octagon's cut corners and the polygons are drawn from `seed`."""
    rng = np.random.default_rng(seed)
    cut = float(rng.uniform(30, 70))
    outline = [(cut, 0), (SIZE - cut, 0), (SIZE, cut), (SIZE, SIZE - cut), (SIZE - cut, SIZE), (cut, SIZE),
               (0, SIZE - cut), (0, cut)]
    walls = [[*outline[k], *outline[(k + 1) % 8]] for k in range(8)]
    placed: list[tuple[float, float, float]] = []
    for _ in range(200):
        if len(placed) == 4:
            break
        x, y, radius = float(rng.uniform(50, 190)), float(rng.uniform(80, 200)), float(rng.uniform(8, 22))
        if math.dist((x, y), START) < radius + 40 or \
                any(math.dist((x, y), (px, py)) < radius + pr + 30 for px, py, pr in placed):
            continue
        placed.append((x, y, radius))
        walls += _polygon(x, y, radius, int(rng.integers(3, 7)), float(rng.uniform(0, math.pi)))
    lines = "\n".join(f"  - [{', '.join(f'{v:.2f}' for v in wall)}]" for wall in walls)
    return f"walls:\n{lines}\nstart: {{x: {START[0]}, y: {START[1]}, heading: {float(rng.uniform(60, 120)):.2f}}}\n"


def run_one(job: tuple[str, int, int]) -> tuple[str, int, int, str, int]:
    walk, room, seed = job
    world = parse_world(slanted_room(room), f"slanted_{room}.yaml")
    summary = simulate(compile_mission(WALKS[walk]).instructions, world, seed=seed, record_trace=False).summary
    return walk, room, seed, str(summary["outcome"]), summary["collisions"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rooms", type=int, default=60)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    jobs = [(walk, room, seed) for walk in WALKS for room in range(args.rooms) for seed in range(args.seeds)]
    with ProcessPoolExecutor(args.jobs) as pool:
        results = list(pool.map(run_one, jobs, chunksize=4))
    for walk in WALKS:
        mine = [r for r in results if r[0] == walk]
        outcomes = Counter(r[3] for r in mine)
        hit = [f"room {r[1]} seed {r[2]}" for r in mine if r[4]]
        print(f"{walk:26s} {len(mine)} runs: " + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items()))
              + f"; {len(hit)} with a collision" + (f" ({', '.join(hit)})" if hit else ""))


if __name__ == "__main__":
    main()
