from pathlib import Path

import pytest

from nlgraph.compiler import compile_mission
from nlgraph.sim.loop import simulate
from nlgraph.sim.physics import RoverSpec
from nlgraph.sim.world import load_world

ROOT = Path(__file__).resolve().parent.parent
CORPUS = sorted((ROOT / "corpus").glob("*.txt"))


@pytest.fixture
def corpus_dir() -> Path:
    return ROOT / "corpus"


def mission(name):
    result = compile_mission((ROOT / "corpus" / f"{name}.txt").read_text(encoding="utf-8"), name)
    assert result.ok
    return result


def run(name, seed=0, world=None, **kw):
    """The mission in its world (or `world`) on the rover it was written for (its `# turning-radius:`
    line), as `nlgraph run` drives it, unless `spec` says otherwise."""
    compiled = mission(name)
    kw.setdefault("spec", RoverSpec(turning_radius=compiled.program.turning_radius or 0.0))
    return simulate(compiled.instructions, world or load_world(compiled.program.world), seed=seed, **kw)
