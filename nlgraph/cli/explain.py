"""`nlgraph explain`: what each sentence will do — its one reading and the instructions it became."""

from __future__ import annotations

import json
import sys

from nlgraph.instruction import InstructionLike
from nlgraph.cli.common import compile_or_report, lexicon_option
from nlgraph.compiler import Compiled
from nlgraph.ir.explain import explain
from nlgraph.verify.cfg import CONDITIONAL
from nlgraph.verify.dot import describe_instruction


def _target(index: int) -> str:
    return "END" if index == -1 else str(index)


def _instruction_line(ins: InstructionLike) -> str:
    kind = ins["inst_type"]
    if kind in CONDITIONAL and kind != "loop_wait":
        route = f"true → {_target(ins['inst_next'])}, false → {_target(ins['inst_fail_next'])}"
    elif kind == "loop_wait":
        route = f"waits while true, then → {_target(ins['inst_fail_next'])}"
    else:
        route = f"→ {_target(ins['inst_next'])}"
    return f"{ins['inst_count']:>5}  {'  ' * ins['tier']}{kind:<10} {describe_instruction(ins):<40} {route}".rstrip()


def explained_text(name: str, compiled: Compiled) -> str:
    """The text `nlgraph explain` prints for a compiled mission."""
    lines = []
    for step in explain(compiled.statements, compiled.instructions, compiled.source.text, compiled.sentences):
        lines.append(f"{name}:{step.line}:{step.column}  {step.text}")
        lines.extend(("  means  " if k == 0 else "         ") + line for k, line in enumerate(step.reading))
        lines.extend(_instruction_line(compiled.instructions[index]) for index in step.instructions)
        lines.append("")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    mission = compile_or_report(args)
    if mission is None:
        return 1
    compiled = mission.compiled
    if args.format == "json":
        steps = explain(compiled.statements, compiled.instructions, compiled.source.text, compiled.sentences)
        print(json.dumps({"path": mission.name, "steps": [
            {"line": s.line, "column": s.column, "text": s.text, "reading": "\n".join(s.reading),
             "instructions": list(s.instructions)} for s in steps]}, indent=2, ensure_ascii=False))
        return 0
    sys.stdout.write(explained_text(mission.name, compiled))
    return 0


def register(sub) -> None:
    explain_parser = sub.add_parser("explain", help="show what each sentence means and the instructions it became")
    explain_parser.add_argument("file", metavar="FILE")
    explain_parser.add_argument("--format", choices=["text", "json"], default="text")
    lexicon_option(explain_parser)
    explain_parser.set_defaults(func=run)
