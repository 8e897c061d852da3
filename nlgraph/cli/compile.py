"""`nlgraph compile`: the instruction array of a mission (refused, like `check`, when it has errors)."""

from __future__ import annotations

import itertools
import json

from nlgraph.cli.common import compile_or_report, lexicon_option, write_output


def run(args) -> int:
    result = compile_or_report(args)
    if result is None:
        return 1
    # in pieces: 100k sentences make ~150 MB of JSON, which as one string doubled the peak memory
    pieces = json.JSONEncoder(indent=2).iterencode(result.instructions)
    write_output(itertools.chain(pieces, ["\n"]), args.output)
    return 0


def register(sub) -> None:
    comp = sub.add_parser("compile", help="print the instruction array of a mission")
    comp.add_argument("file", metavar="FILE")
    comp.add_argument("-o", "--output", metavar="OUT.json")
    lexicon_option(comp)
    comp.set_defaults(func=run)
