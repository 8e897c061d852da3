"""`nlgraph prove FILE`: model-check a mission with SPIN (docs/verify.md, "Proofs"), and `nlgraph
export --promela FILE` for people who run SPIN themselves."""

from __future__ import annotations

import json
import re
import sys
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from nlgraph.cli.common import EXIT_USAGE, Mission, UsageError, compile_or_report, lexicon_option, write_output
from nlgraph.diagnostics import Diagnostic, NO_SPAN, Span, fail, render, warn
from nlgraph.instruction import source_of
from nlgraph.verify.cfg import instruction_span
from nlgraph.verify.promela import ENVIRONMENTS, LTL_WORDS, PROPERTIES, PROPOSITIONS, to_promela

Z3_MISSING = ("finding the branches no path takes needs z3: `pip install 'nlgraph[prove]'` (or prove one property "
              "with --property)")
CODES = {"safety": "P101", "pan": "P102", "measured": "P103", "termination": "P104", "ltl": "P110", "sanity": "P100"}
WHAT = {
    "safety": ("the rover can drive toward something closer than its stopping distance here: the program relies "
               "on the safety stop", "look before this motion, e.g. `while the forward distance is greater than "
               "20 inches, move forward`"),
    "pan": ("this reads the side distance while the pan head faces elsewhere on some path",
            "pan the camera to that side before this sentence on every path to it"),
    "measured": ("on some path this test reads a stored distance before anything measured it",
                 "get the distance before this sentence on every path to it"),
    "termination": ("a run can go round here for ever: the program does not end by itself, even though the nodes "
                    "answer, the world is bounded and the camera shows the ball at some of the tests that look for it",
                    "give the loop a way out that the rover's own motion brings about (e.g. a test of the distance "
                    "ahead), or stop the rover where it can wait for ever"),
    "ltl": ("the property given with --ltl does not hold", "the counterexample below shows a run that breaks it"),
}
if TYPE_CHECKING:
    from nlgraph.verify.branches import Branches
    from nlgraph.verify.prove import Dead, Result

LTL_OPERATORS = {"X", "U", "V", "W", "true", "false"}


def _check_ltl(formula: str) -> None:
    unknown = sorted({w for w in LTL_WORDS.findall(formula)} - set(PROPOSITIONS) - LTL_OPERATORS)
    if unknown:
        raise UsageError(f"--ltl: unknown proposition {', '.join(unknown)}; use {', '.join(PROPOSITIONS)} with "
                         "[] (always), <> (eventually), !, &&, ||, ->, U")
    if not re.fullmatch(r"[A-Za-z_0-9\s()\[\]<>!&|\-UXVW]+", formula):
        raise UsageError("--ltl: only propositions, [] <> ! && || -> U X and parentheses are allowed")


def _inconclusive_help(note: str) -> str:
    if any(word in note for word in ("budget", "depth or memory", "not complete")):
        return "give it more time with --time-limit, or prove a shorter mission"
    return "see docs/verify.md, section Proofs, for what the model covers"


def _span(mission: Mission, index: int | None) -> Span:
    if index is None or not 0 <= index < len(mission.instructions):
        return NO_SPAN
    return instruction_span(mission.instructions[index], NO_SPAN)


def _sentence(mission: Mission, index: int) -> str:
    return str(source_of(mission.instructions[index]).get("text", ""))


def _table(mission: Mission, result) -> tuple[str, ...]:
    rows = ["counterexample (shortest first), tick by tick:"]
    for tick in result.trail[-12:]:
        ran = "; ".join(f"{i} `{_sentence(mission, i)}`" for i in tick.instructions) or "(waiting)"
        head = "start: " if tick.number == 0 else f"tick {tick.number}: ran {ran} -> "
        rows.append(head + (f"front {tick.front}, back {tick.back}, pan {tick.pan}, "
                                                         f"rover {tick.motion}, pan head {tick.pan_dir}"
                                                         f"{', ball seen' if tick.ball else ''}" if tick.motion else ""))
    if len(result.trail) > 12:
        rows.insert(1, f"({len(result.trail) - 12} earlier ticks not shown)")
    return tuple(rows)


def diagnostic_for(mission: Mission, result, replayed=None) -> Diagnostic | None:
    where = f"under the {result.environment} world"
    if result.status == "holds":
        return None
    if result.status == "inconclusive":
        return warn("P100", f"{result.prop}: inconclusive {where}: {result.note}", NO_SPAN,
                    _inconclusive_help(result.note))
    message, help_text = WHAT[result.prop]
    if result.prop == "safety" and result.detail:
        message = message.replace("something", f"something ({result.detail} sensor)")
    found = fail(CODES[result.prop], f"{message} ({where})", _span(mission, result.at), help_text)
    notes = _table(mission, result)
    if replayed is not None:
        notes += (f"replayed on the runtime nodes with these readings: {replayed.summary}"
                  + ((" — the same run" if result.prop == "ltl" else " — the same fault") if replayed.agrees else ""),)
    return Diagnostic(found.code, found.severity, found.message, found.span, found.help, notes)


def _why(decided, test: int, edge: str) -> tuple[str, ...]:
    """z3's reasons an edge is never taken, as notes (none when z3 did not find it)."""
    for found in decided.never if decided is not None else ():
        if (found.test, found.edge) == (test, edge) and found.reasons:
            return (f"why (z3, every path with each loop unrolled {decided.unroll} passes): "
                    + "; ".join(found.reasons),)
    return ()


def dead_diagnostic(mission: Mission, dead, environment: str, decided=None) -> Diagnostic:
    test = _sentence(mission, dead.test)
    if dead.loop_never_ends:
        what = "wait" if mission.instructions[dead.test]["inst_type"] == "loop_wait" else "loop"
        return warn("P120", f"this {what} never ends under the {environment} world: its test `{test}` stays true in "
                    "every run", _span(mission, dead.test), "measure what the test reads inside the loop, or give it "
                    "a condition the rover's own motion can change")
    found = warn("P120", f"this never runs under the {environment} world: the test before it (`{test}`, instruction "
                 f"{dead.test}) is never {dead.edge} when it gets here", _span(mission, dead.inst),
                 "remove it, or change the test: an earlier test already decides it")
    return replace(found, notes=_why(decided, dead.test, dead.edge))


def decided_diagnostic(mission: Mission, edge, environment: str, decided) -> Diagnostic:
    """A test z3 finds always true (or always false) where it runs, though what its other edge
    leads to runs on other paths."""
    always = "false" if edge.edge == "true" else "true"
    found = warn("P121", f"this test is always {always} here under the {environment} world: its {edge.edge} edge is "
                 "never taken", _span(mission, edge.test),
                 "remove the test, or change it: earlier tests (or the sensors' range) already decide it")
    return replace(found, notes=_why(decided, edge.test, edge.edge))


@dataclass(frozen=True, slots=True)
class Proofs:
    results: list[Result]  # one per property
    dead: list[Dead] = field(default_factory=list)  # SPIN's dead branches
    reach: Result | None = None  # the dead-branch search's result, or None when not asked
    decided: Branches | None = None  # z3's edges no path takes, or None when not asked


def proofs(mission: Mission, properties, environment: str, ltl: str | None, time_limit: float, with_branches: bool,
           unroll: int = 3) -> Proofs:
    """The properties, and with `with_branches` the dead branches (SPIN's full search) and the
    edges no path takes (z3); raises ToolMissing without SPIN, or without z3 for the branches."""
    from nlgraph.verify.prove import ToolMissing, dead_branches, prove

    if with_branches:
        try:
            from nlgraph.verify.branches import branches
        except ImportError:
            raise ToolMissing(Z3_MISSING) from None
    results = prove(mission.instructions, properties, environment, ltl, time_limit)
    if not with_branches:
        return Proofs(results)
    dead, reach = dead_branches(mission.instructions, environment, time_limit)
    return Proofs(results, dead, reach, branches(mission.instructions, environment, unroll, time_limit))


def proof_diagnostics(mission: Mission, found: Proofs, environment: str, replays=None) -> list[Diagnostic]:
    replays = replays or {}
    diagnostics = [d for d in (diagnostic_for(mission, r, replays.get(r.prop)) for r in found.results) if d is not None]
    diagnostics += [dead_diagnostic(mission, d, environment, found.decided) for d in found.dead]
    if found.reach is not None and found.reach.status == "inconclusive":
        diagnostics.append(warn("P100", f"dead branches: inconclusive under the {environment} world: "
                                f"{found.reach.note}", NO_SPAN, _inconclusive_help(found.reach.note)))
    decided = found.decided
    if decided is not None and not decided.complete:
        diagnostics.append(warn("P100", f"branches (z3): inconclusive under the {environment} world: {decided.note}",
                                NO_SPAN, "give it more time with --time-limit, or a smaller --unroll"))
    elif decided is not None:
        spin = {(d.test, d.edge) for d in found.dead}
        diagnostics += [decided_diagnostic(mission, e, environment, decided) for e in decided.never
                        if (e.test, e.edge) not in spin]
    return diagnostics


def run(args) -> int:
    from nlgraph.verify.prove import ToolMissing

    properties = PROPERTIES if args.property == "all" else (args.property,)
    if args.ltl is not None:
        _check_ltl(args.ltl)
    if not 0 < args.time_limit <= 3600:
        raise UsageError("--time-limit must be greater than 0 and at most 3600 seconds")
    if not 1 <= args.unroll <= 20:
        raise UsageError("--unroll must be a whole number from 1 to 20")
    mission = compile_or_report(args)
    if mission is None:
        return 1
    try:
        found = proofs(mission, properties, args.env, args.ltl, args.time_limit,
                       with_branches=args.property == "all", unroll=args.unroll)
    except ToolMissing as missing:
        print(f"nlgraph: error: {missing}", file=sys.stderr)
        return EXIT_USAGE
    results = found.results
    replays = {}
    if args.replay:
        from nlgraph.verify.replay import replay

        replays = {r.prop: replay(mission.instructions, r) for r in results if r.status == "fails"}
    diagnostics = proof_diagnostics(mission, found, args.env, replays)
    if args.format == "json":
        print(json.dumps(_json(mission, found, args.env, replays), indent=2))
    else:
        for diagnostic in diagnostics:
            print(render(diagnostic, mission.compiled.source), file=sys.stdout)
        for r in results:
            figures = f" ({r.states:,} states, {r.seconds:.2f} s, {r.memory_mb:.0f} MB)" if r.states else ""
            print(f"{mission.name}: {r.prop}: {r.status} under the {r.environment} world{figures}")
        if found.reach is not None and found.reach.status == "holds":
            print(f"{mission.name}: dead branches: {len(found.dead)} under the {args.env} world")
        if found.decided is not None and found.decided.complete:
            d = found.decided
            print(f"{mission.name}: edges no path takes (z3, each loop unrolled {d.unroll} passes): {len(d.never)} "
                  f"({d.states:,} states, {d.seconds:.2f} s)")
    return 1 if any(r.status == "fails" for r in results) else 0


def _json(mission: Mission, found: Proofs, environment: str, replays: dict) -> dict:
    decided = found.decided
    return {"path": mission.name, "environment": environment, "results": [
        {"property": r.prop, "status": r.status, "states": r.states, "seconds": r.seconds, "memory_mb": r.memory_mb,
         "instruction": r.at, "note": r.note,
         **({"replay": {"agrees": replays[r.prop].agrees, "summary": replays[r.prop].summary,
                        "instruction": replays[r.prop].at}} if r.prop in replays else {}),
         "trail": [{"tick": t.number, "instructions": list(t.instructions), "front": t.front, "back": t.back,
                    "pan": t.pan, "motion": t.motion, "pan_head": t.pan_dir, "ball_seen": t.ball}
                   for t in r.trail]} for r in found.results],
        "dead_branches": [{"instruction": d.inst, "test": d.test, "edge": d.edge, "loop_never_ends": d.loop_never_ends}
                          for d in found.dead],
        **({"branches": {"complete": decided.complete, "unroll": decided.unroll, "states": decided.states,
                         "seconds": round(decided.seconds, 3), "note": decided.note,
                         "never_taken": [{"test": e.test, "edge": e.edge, "reasons": list(e.reasons)}
                                         for e in decided.never]}} if decided is not None else {})}


def export(args) -> int:
    if args.ltl is not None:
        _check_ltl(args.ltl)
    mission = compile_or_report(args)
    if mission is None:
        return 1
    prop = "safety" if args.property == "all" else args.property
    try:
        model = to_promela(mission.instructions, args.env, prop, args.ltl)
    except ValueError as unsupported:
        print(f"{mission.name}: error: {unsupported}", file=sys.stderr)
        return 1
    write_output(model, args.output)
    return 0


def _common(parser) -> None:
    parser.add_argument("file", metavar="FILE")
    parser.add_argument("--env", choices=ENVIRONMENTS, default="static",
                        help="static: the world stands still (default); free: any reading at any tick")
    parser.add_argument("--ltl", metavar="FORMULA", help=f"a property of your own over {', '.join(PROPOSITIONS)}")
    lexicon_option(parser)


def register(sub) -> None:
    parser = sub.add_parser("prove", help="model-check a mission with SPIN: safety, pan head, measured values, termination, --ltl")
    _common(parser)
    parser.add_argument("--property", choices=(*PROPERTIES, "all"), default="all")
    parser.add_argument("--time-limit", type=float, default=60.0, metavar="S", help="seconds per property (default 60)")
    parser.add_argument("--unroll", type=int, default=3, metavar="N",
                        help="passes of each loop z3 follows when it looks for edges no path takes (default 3)")
    parser.add_argument("--replay", action="store_true",
                        help="run the runtime nodes on each counterexample's readings (scripted sensors) to show the fault")
    parser.add_argument("--format", choices=["text", "json"], default="text")
    parser.set_defaults(func=run)
    exporter = sub.add_parser("export", help="write a mission's Promela model (for your own SPIN runs)")
    exporter.add_argument("--promela", action="store_true", required=True, help="the Promela model (the only format)")
    _common(exporter)
    exporter.add_argument("--property", choices=(*PROPERTIES, "all"), default="safety")
    exporter.add_argument("-o", "--output", metavar="OUT.pml")
    exporter.set_defaults(func=export)
