"""Regenerate the path pictures of every thesis mission: `python bench/pictures.py [OUT_DIR]`
(default docs/img/). Each mission runs in its world with seed 0, like `nlgraph run --plot`."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.sim.loop import simulate  # noqa: E402
from nlgraph.sim.plot import encode_png, plot_run  # noqa: E402
from nlgraph.sim.world import load_world  # noqa: E402


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for mission in sorted((ROOT / "corpus").glob("*.txt")):
        compiled = compile_mission(mission.read_text(encoding="utf-8"), mission.name)
        world = load_world(compiled.program.world or "open")
        result = simulate(compiled.instructions, world, seed=0, record_trace=False)
        target = out / f"{mission.stem}.png"
        target.write_bytes(encode_png(plot_run(world, result.path, result.starts, result.summary, mission.name)))
        print(f"{target.relative_to(ROOT) if target.is_relative_to(ROOT) else target}: "
              f"{result.summary['outcome']}, {result.summary['sim_time_s']:.1f} s")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "img")
