"""The `nlgraph` command: check | compile | graph | run | worlds.

Side effects (files, terminal, exit codes) live here; every stage it calls is pure.
Exit codes: 0 success (warnings allowed), 1 errors in the input, 2 usage or I/O problems.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from nlgraph import __version__
from nlgraph.diagnostics import CompileError, Diagnostic, Source, fail, has_errors, render

MAX_INPUT_BYTES = 64 * 1024 * 1024


class UsageError(Exception):
    """Bad arguments or unreadable files: exit code 2."""


def read_text(path: str) -> tuple[str, str | None, Diagnostic | None]:
    """(name, text, diagnostic): text is None when the file is not a readable UTF-8 mission."""
    name = "<stdin>" if path == "-" else path
    try:
        data = sys.stdin.buffer.read() if path == "-" else Path(path).read_bytes()
    except IsADirectoryError:
        raise UsageError(f"{path}: is a directory; give a mission file") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if len(data) > MAX_INPUT_BYTES:
        return name, None, fail("E002", f"file is {len(data)} bytes; the limit is {MAX_INPUT_BYTES}",
                                help="split the mission into smaller files")
    if b"\x00" in data:
        return name, None, fail("E002", "this is a binary file, not a mission text",
                                help="give a plain-text file with one English instruction per line")
    try:
        return name, data.decode("utf-8-sig"), None
    except UnicodeDecodeError as exc:
        source = Source(name, data[: exc.start].decode("utf-8", "replace"))
        span = source.span(len(source.text), len(source.text) + 1)
        return name, None, fail("E002", f"the file is not UTF-8 text (bad byte at offset {exc.start})", span,
                                "save the file as UTF-8")


def _lexicon(args):
    from nlgraph.grammar.lexicon import load_lexicon

    paths = [p for p in os.environ.get("NLGRAPH_LEXICON", "").split(os.pathsep) if p]
    paths += list(getattr(args, "lexicon", None) or [])
    return load_lexicon(tuple(paths))


def _print_diagnostics(diagnostics, source, stream) -> None:
    for diagnostic in diagnostics:
        print(render(diagnostic, source), file=stream)


def compile_file(path: str, args):
    """(name, source, Compiled | None, diagnostics) for one mission file."""
    from nlgraph.compiler import compile_mission

    name, text, problem = read_text(path)
    if problem is not None:
        return name, None, None, [problem]
    try:
        compiled = compile_mission(text, name, _lexicon(args))
    except CompileError as error:  # a broken user lexicon file
        return name, None, None, error.diagnostics
    return name, compiled.source, compiled, list(compiled.diagnostics)


def with_verification(instructions, source, diagnostics: list) -> list:
    """The diagnostics plus the verifier's findings, in source order (verified only when the
    instructions exist and nothing before was an error)."""
    from nlgraph.verify import verify_instructions

    if instructions is None or has_errors(diagnostics):
        return diagnostics
    found = diagnostics + verify_instructions(instructions, source)
    return sorted(found, key=lambda d: (d.span.line, d.span.column))


def check_file(path: str, args):
    """compile_file, then the verifier: what `check` and `run` both need."""
    name, source, compiled, diagnostics = compile_file(path, args)
    instructions = compiled.instructions if compiled and compiled.ok else None
    return name, source, compiled, with_verification(instructions, source, diagnostics)


def cmd_check(args) -> int:
    reports = []
    failed = False
    for path in args.files:
        if args.instructions:
            name, source, instructions, diagnostics = _load_instructions(path)
            diagnostics = with_verification(instructions, source, diagnostics)
        else:
            name, source, compiled, diagnostics = check_file(path, args)
            instructions = compiled.instructions if compiled and compiled.ok else None
        ok = not has_errors(diagnostics)
        failed |= not ok
        reports.append((name, source, ok, len(instructions or []), diagnostics))
    if args.format == "json":
        print(json.dumps({"files": [{"path": name, "ok": ok, "instructions": count,
                                     "diagnostics": [d.to_json() for d in diagnostics]}
                                    for name, _, ok, count, diagnostics in reports]}, indent=2))
    else:
        for name, source, ok, count, diagnostics in reports:
            _print_diagnostics(diagnostics, source or Source(name, ""), sys.stdout)
            errors = sum(d.severity == "error" for d in diagnostics)
            warnings = len(diagnostics) - errors
            status = f"ok, {count} instruction{'s' * (count != 1)}" if ok else f"{errors} error{'s' * (errors != 1)}"
            extra = f", {warnings} warning{'s' * (warnings != 1)}" if warnings else ""
            print(f"{name}: {status}{extra}")
    return 1 if failed else 0


def _load_instructions(path: str):
    from nlgraph.verify.cfg import parse_instruction_json

    name, text, problem = read_text(path)
    if problem is not None:
        return name, None, None, [problem]
    source = Source(name, text)
    instructions, diagnostics = parse_instruction_json(text, source)
    return name, source, instructions, diagnostics


def _write_output(text: str, out: str | None) -> None:
    if out in (None, "-"):
        sys.stdout.write(text)
        return
    try:
        Path(out).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"{out}: cannot write ({exc.strerror or exc})") from None


def _compile_or_report(args):
    name, source, compiled, diagnostics = compile_file(args.file, args)
    _print_diagnostics(diagnostics, source or Source(name, ""), sys.stderr)
    if compiled is None or not compiled.ok:
        return None
    return compiled


def cmd_compile(args) -> int:
    compiled = _compile_or_report(args)
    if compiled is None:
        return 1
    _write_output(json.dumps(compiled.instructions, indent=2) + "\n", args.output)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="nlgraph", description="Program a rover in plain English.")
    parser.add_argument("--version", action="version", version=f"nlgraph {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def lexicon_option(p):
        p.add_argument("--lexicon", action="append", metavar="FILE",
                       help="extra lexicon file with synonyms (repeatable; see docs/lexicon.md)")

    check = sub.add_parser("check", help="compile and verify missions, report every problem")
    check.add_argument("files", nargs="+", metavar="FILE", help="mission files (- for stdin)")
    check.add_argument("--format", choices=["text", "json"], default="text")
    check.add_argument("--instructions", action="store_true",
                       help="the files are instruction arrays (JSON) to verify, not English")
    lexicon_option(check)
    check.set_defaults(func=cmd_check)

    comp = sub.add_parser("compile", help="print the instruction array of a mission")
    comp.add_argument("file", metavar="FILE")
    comp.add_argument("-o", "--output", metavar="OUT.json")
    lexicon_option(comp)
    comp.set_defaults(func=cmd_compile)

    from nlgraph import cli_more

    cli_more.add_commands(sub, lexicon_option)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as error:
        print(f"nlgraph: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("nlgraph: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
