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


def run(args) -> int:
    reports = []
    for path in args.files:
        if args.instructions:
            result, count = _instruction_file(path)
        else:
            result = check_file(path, args)
            count = len(result.compiled.instructions) if result.compiled and result.compiled.ok else 0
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
    lexicon_option(check)
    check.set_defaults(func=run)
