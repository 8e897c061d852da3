"""`nlgraph worlds`: the built-in worlds; `nlgraph worlds generate …`: worlds nobody shaped for a
mission (seeded mazes, rooms with boxes, variants of the thesis's worlds)."""

from __future__ import annotations

import re
import sys

from nlgraph.cli.common import UsageError, write_output

MAX_CELLS = 40
MAX_SIZE = 10_000.0
NARROWEST_FOLLOWED = 34.0  # measured: docs/sim.md, the corridors the macros are made for


def _corridors(text: str) -> tuple[float, float | None]:
    """`48` (one width) or `36-60` (each column and row of cells its own width in that range)."""
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*(?:[-–]\s*(\d+(?:\.\d+)?)\s*)?", text)
    if not match:
        raise UsageError(f"--corridor must be a width in inches, such as 48, or a range, such as 36-60; not {text!r}")
    narrowest, widest = float(match.group(1)), float(match.group(2)) if match.group(2) else None
    if not all(24 <= w <= 240 for w in (narrowest, widest or narrowest)):
        raise UsageError("--corridor must be from 24 to 240 inches (the rover is 10 x 7 in)")
    if widest is not None and widest < narrowest:
        raise UsageError(f"--corridor {text}: write the narrowest width first, e.g. 36-60")
    return narrowest, widest


def _pair(text: str, what: str) -> tuple[float, float]:
    match = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*[x×]\s*(\d+(?:\.\d+)?)\s*", text or "")
    if not match:
        raise UsageError(f"--size must look like 5x5, not {text!r} ({what})")
    return float(match.group(1)), float(match.group(2))


def _generate(args) -> dict:
    from nlgraph.sim import generate
    from nlgraph.sim.world import builtin_worlds, load_world

    if args.seed < 0:
        raise UsageError("--seed must be 0 or more")
    if args.kind == "maze":
        columns, rows = _pair(args.size or "5x5", "cells")
        if columns != int(columns) or rows != int(rows) or not (1 <= columns <= MAX_CELLS and 1 <= rows <= MAX_CELLS) \
                or columns * rows < 2:
            raise UsageError(f"a maze has 1 to {MAX_CELLS} whole cells each way (at least 2 in all)")
        narrowest, widest = _corridors(args.corridor)
        if narrowest < NARROWEST_FOLLOWED:
            print(f"note: the maze and wall-follow macros find their way in corridors of {NARROWEST_FOLLOWED:g} in "
                  f"and wider; in {narrowest:g}-in ones an opening one cell deep reads as a wall, and `follow the "
                  "maze` can go back and forth until the timeout (docs/sim.md)", file=sys.stderr)
        return generate.maze(int(columns), int(rows), narrowest, args.seed, widest=widest)
    if args.kind == "room":
        width, height = _pair(args.size or "240x240", "inches")
        if not (120 <= width <= MAX_SIZE and 120 <= height <= MAX_SIZE):
            raise UsageError(f"a room is 120 to {MAX_SIZE:g} inches each way")
        if not 0 <= args.boxes <= 50:
            raise UsageError("--boxes must be from 0 to 50")
        return generate.room(width, height, args.boxes, args.seed)
    if args.base not in builtin_worlds():
        raise UsageError(f"a variant starts from a built-in world ({', '.join(builtin_worlds())}), not {args.base!r}")
    if not 0.5 <= args.scale <= 2.0 or not 0 <= args.jitter <= 12:
        raise UsageError("--scale must be from 0.5 to 2 and --jitter from 0 to 12 inches")
    return generate.variant(load_world(args.base), args.scale, args.jitter, args.seed)


def run(args) -> int:
    from nlgraph.sim.world import builtin_worlds, load_world

    if getattr(args, "kind", None):
        from nlgraph.sim.generate import to_world, to_yaml

        data = _generate(args)
        to_world(data)  # what we write must load
        write_output(to_yaml(data), args.output)
        if args.output not in (None, "-"):
            print(f"wrote {args.output}: {data['description']}", file=sys.stderr)
        return 0
    for name in builtin_worlds():
        world = load_world(name)
        print(f"{name:10s} {' '.join(world.description.split())}")
    return 0


def register(sub) -> None:
    worlds = sub.add_parser("worlds", help="list the built-in worlds, or generate one")
    worlds.set_defaults(func=run, kind=None)
    kinds = worlds.add_subparsers(dest="action")
    generate = kinds.add_parser("generate", help="write a generated world file (YAML)")
    generate.add_argument("kind", choices=["maze", "room", "variant"])
    generate.add_argument("base", nargs="?", help="variant: the built-in world to start from")
    generate.add_argument("--size", help="maze: cells, e.g. 5x5; room: inches, e.g. 240x240")
    generate.add_argument("--corridor", default="48", help="maze: corridor width in inches (default 48), or a range "
                          "such as 36-60: each column and row of cells its own width")
    generate.add_argument("--boxes", type=int, default=3, help="room: how many boxes (default 3)")
    generate.add_argument("--scale", type=float, default=1.0, help="variant: scale the corridors (e.g. 0.75, 1.25)")
    generate.add_argument("--jitter", type=float, default=0.0, help="variant: move wall ends by up to this many inches")
    generate.add_argument("--seed", type=int, default=0)
    generate.add_argument("-o", "--output", metavar="OUT.yaml")
    generate.set_defaults(func=run)
