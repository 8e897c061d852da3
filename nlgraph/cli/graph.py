"""`nlgraph graph`: the instruction tree as DOT, or rendered to SVG/PNG by Graphviz's `dot`."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from nlgraph.cli.common import UsageError, compile_or_report, lexicon_option, write_output
from nlgraph.verify.dot import to_dot

FORMATS = (".dot", ".gv", ".svg", ".png")


def run(args) -> int:
    out = args.output
    suffix = Path(out).suffix.lower() if out else ".dot"
    if suffix not in FORMATS:
        raise UsageError(f"{out}: unknown graph format `{suffix or '(none)'}`; use .dot, .svg or .png")
    result = compile_or_report(args)
    if result is None:
        return 1
    dot = to_dot(result.instructions, Path(result.name).name)
    if suffix in (".dot", ".gv"):
        write_output(dot, out)
        return 0
    if args.keep_dot:
        write_output(dot, str(Path(out).with_suffix(".dot")))
    program = shutil.which("dot")
    if program is None:
        raise UsageError(f"cannot render {suffix[1:].upper()}: Graphviz's `dot` is not installed "
                         "(Debian: apt-get install graphviz); write a .dot file instead")
    # the DOT text goes in on stdin and the picture comes back on stdout: no file name reaches `dot`
    rendered = subprocess.run([program, f"-T{suffix[1:]}"], input=dot.encode(), capture_output=True)
    if rendered.returncode != 0:
        raise UsageError(f"Graphviz failed to render {out}: {rendered.stderr.decode(errors='replace').strip()}")
    write_output(rendered.stdout, out)
    print(f"wrote {out}" + (f" (and {Path(out).with_suffix('.dot')})" if args.keep_dot else ""), file=sys.stderr)
    return 0


def register(sub) -> None:
    graph = sub.add_parser("graph", help="export the instruction tree (DOT; SVG/PNG with Graphviz)")
    graph.add_argument("file", metavar="FILE")
    graph.add_argument("-o", "--output", metavar="OUT.dot|.svg|.png")
    graph.add_argument("--keep-dot", action="store_true", help="with .svg/.png, also write the .dot beside it")
    lexicon_option(graph)
    graph.set_defaults(func=run)
