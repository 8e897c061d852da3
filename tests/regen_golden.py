"""Rewrite tests/golden/*.json from corpus/*.txt and the paraphrase readings from
corpus/paraphrases/accepted.txt. Run after an intended change, then review the diff:
    python tests/regen_golden.py
"""

import json
from pathlib import Path

from nlgraph.cli.explain import explained_text
from nlgraph.compiler import compile_mission
from paraphrases import FOLDER, GOLDEN, cases

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    for mission in sorted((ROOT / "corpus").glob("*.txt")):
        compiled = compile_mission(mission.read_text(encoding="utf-8"), mission.name)
        assert compiled.ok, [d.message for d in compiled.diagnostics]
        out = ROOT / "tests" / "golden" / (mission.stem + ".json")
        out.write_text(json.dumps(compiled.instructions, indent=1) + "\n", encoding="utf-8")
        print(f"{out.relative_to(ROOT)}: {len(compiled.instructions)} instructions")
    GOLDEN.mkdir(parents=True, exist_ok=True)
    readings = []
    for name, text in cases(FOLDER / "accepted.txt"):
        compiled = compile_mission(text, name)
        assert compiled.ok, (name, [d.message for d in compiled.diagnostics])
        readings.append(f"=== {name}\n{explained_text(name, compiled)}")
    (GOLDEN / "accepted.explain").write_text("".join(readings), encoding="utf-8")
    print(f"{GOLDEN.relative_to(ROOT)}/accepted.explain: {len(readings)} readings")


if __name__ == "__main__":
    main()
