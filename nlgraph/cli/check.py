"""`nlgraph check`: compile and verify missions (or verify instruction arrays); report everything."""

from __future__ import annotations

import json
import sys

from nlgraph.cli.common import FileResult, check_file, lexicon_option, print_diagnostics, read_text, verified
from nlgraph.diagnostics import Source, has_errors


def _instruction_file(path: str) -> tuple[FileResult, int]:
    from nlgraph.verify.cfg import parse_instruction_json

    name, text, problem = read_text(path)
    if text is None:
        return FileResult(name, None, None, [problem] if problem else []), 0
    source = Source(name, text)
    instructions, diagnostics = parse_instruction_json(text, source)
    return FileResult(name, source, None, verified(instructions, source, diagnostics)), len(instructions or [])


def _with_proofs(result: FileResult, stream) -> None:
    """The model checker's findings added to a mission that checked without errors (docs/verify.md)."""
    from nlgraph.cli.prove import proof_diagnostics, proofs
    from nlgraph.verify.prove import ToolMissing
    from nlgraph.verify.promela import PROPERTIES

    mission = result.mission()
    if mission is None:
        return
    try:
        found = proofs(mission, PROPERTIES, "static", None, 60.0, with_branches=True)
    except ToolMissing as missing:
        print(f"note: --prove skipped for {result.name}: {missing}", file=stream)
        return
    result.diagnostics.extend(proof_diagnostics(mission, found, "static"))


def run(args) -> int:
    reports = []
    for path in args.files:
        if args.instructions:
            result, count = _instruction_file(path)
        else:
            result = check_file(path, args)
            count = len(result.compiled.instructions) if result.compiled and result.compiled.ok else 0
            if args.prove:
                _with_proofs(result, sys.stderr)
        reports.append((result, not has_errors(result.diagnostics), count))
    if args.format == "json":
        print(json.dumps({"files": [{"path": r.name, "ok": ok, "instructions": count,
                                     "diagnostics": [d.to_json() for d in r.diagnostics]}
                                    for r, ok, count in reports]}, indent=2))
    else:
        for result, ok, count in reports:
            print_diagnostics(result.diagnostics, result.shown_source(), sys.stdout)
            errors = sum(d.severity == "error" for d in result.diagnostics)
            warnings = len(result.diagnostics) - errors
            status = f"ok, {count} instruction{'s' * (count != 1)}" if ok else f"{errors} error{'s' * (errors != 1)}"
            extra = f", {warnings} warning{'s' * (warnings != 1)}" if warnings else ""
            print(f"{result.name}: {status}{extra}")
    return 1 if any(not ok for _, ok, _ in reports) else 0


def register(sub) -> None:
    check = sub.add_parser("check", help="compile and verify missions, report every problem")
    check.add_argument("files", nargs="+", metavar="FILE", help="mission files (- for stdin)")
    check.add_argument("--format", choices=["text", "json"], default="text")
    check.add_argument("--instructions", action="store_true",
                       help="the files are instruction arrays (JSON) to verify, not English")
    check.add_argument("--prove", action="store_true",
                       help="also model-check each mission with SPIN under the static world (nlgraph prove)")
    lexicon_option(check)
    check.set_defaults(func=run)
