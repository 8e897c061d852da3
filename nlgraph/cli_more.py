"""Subcommands beyond check/compile: graph, run, worlds."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path


def cmd_graph(args) -> int:
    from nlgraph.cli import UsageError, _compile_or_report, _write_output
    from nlgraph.verify.dot import to_dot

    compiled = _compile_or_report(args)
    if compiled is None:
        return 1
    dot = to_dot(compiled.instructions, Path(compiled.source.name).name)
    out = args.output
    suffix = Path(out).suffix.lower() if out else ".dot"
    if suffix not in (".dot", ".gv", ".svg", ".png"):
        raise UsageError(f"{out}: unknown graph format `{suffix}`; use .dot, .svg or .png")
    if suffix in (".dot", ".gv"):
        _write_output(dot, out)
        return 0
    dot_path = str(Path(out).with_suffix(".dot"))
    _write_output(dot, dot_path)
    program = shutil.which("dot")
    if program is None:
        raise UsageError(f"cannot render {suffix[1:].upper()}: Graphviz's `dot` is not installed "
                         f"(Debian: apt-get install graphviz); the DOT file is at {dot_path}")
    result = subprocess.run([program, f"-T{suffix[1:]}", dot_path, "-o", out], capture_output=True, text=True)
    if result.returncode != 0:
        raise UsageError(f"Graphviz failed to render {out}: {result.stderr.strip()}")
    print(f"wrote {out} (and {dot_path})", file=sys.stderr)
    return 0


def add_commands(sub, lexicon_option) -> None:
    graph = sub.add_parser("graph", help="export the instruction tree (DOT; SVG/PNG with Graphviz)")
    graph.add_argument("file", metavar="FILE")
    graph.add_argument("-o", "--output", metavar="OUT.dot|.svg|.png")
    lexicon_option(graph)
    graph.set_defaults(func=cmd_graph)

    from nlgraph.sim import cli as sim_cli

    sim_cli.add_commands(sub, lexicon_option)
