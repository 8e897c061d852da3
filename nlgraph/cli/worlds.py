"""`nlgraph worlds`: the built-in worlds."""

from __future__ import annotations


def run(args) -> int:
    from nlgraph.sim.world import builtin_worlds, load_world

    for name in builtin_worlds():
        world = load_world(name)
        print(f"{name:10s} {' '.join(world.description.split())}")
    return 0


def register(sub) -> None:
    worlds = sub.add_parser("worlds", help="list the built-in worlds")
    worlds.set_defaults(func=run)
