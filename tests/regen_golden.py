"""Rewrite tests/golden/*.json from corpus/*.txt. Run after an intended change, review the diff:
    python tests/regen_golden.py
"""

import json
from pathlib import Path

from nlgraph.compiler import compile_mission

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    for mission in sorted((ROOT / "corpus").glob("*.txt")):
        compiled = compile_mission(mission.read_text(encoding="utf-8"), mission.name)
        assert compiled.ok, [d.message for d in compiled.diagnostics]
        out = ROOT / "tests" / "golden" / (mission.stem + ".json")
        out.write_text(json.dumps(compiled.instructions, indent=1) + "\n", encoding="utf-8")
        print(f"{out.relative_to(ROOT)}: {len(compiled.instructions)} instructions")


if __name__ == "__main__":
    main()
