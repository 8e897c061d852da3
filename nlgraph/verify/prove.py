"""Model checking with SPIN: each property of nlgraph/verify/promela.py checked on its own model,
under a stated environment, with a time and memory budget. A failed property comes back with its
shortest counterexample (depth-first search first, then breadth-first for the shortest trail) as
a table of ticks. SPIN (Debian's `spin`) and a C compiler must be on PATH."""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from nlgraph.instruction import InstructionLike
from nlgraph.verify.promela import PROPERTIES, TESTS, levels_for, to_promela

MAX_DEPTH = 300_000
MEMORY_MB = 2048
MOTION_NAMES = {0: "stopped", 1: "forward", 2: "backward", 3: "turning", 4: "veering"}
PAN_NAMES = {0: "center", 1: "left", 2: "right"}
MISSING = ("model checking needs SPIN and a C compiler on PATH; on Debian or Ubuntu: "
           "`sudo apt-get install spin gcc`")


class ToolMissing(RuntimeError):
    pass


@dataclass(frozen=True, slots=True)
class Tick:
    """One tick of a counterexample: the instructions run in it, then the readings (tick 0: the
    readings at the start, before any instruction)."""

    number: int
    instructions: tuple[int, ...]
    front: str
    back: str
    pan: str
    motion: str
    pan_dir: str
    ball: bool


@dataclass(frozen=True, slots=True)
class Result:
    prop: str  # safety | pan | measured | termination | ltl
    environment: str
    status: str  # holds | fails | inconclusive
    states: int = 0
    seconds: float = 0.0
    memory_mb: float = 0.0
    at: int | None = None  # the instruction the failure concerns
    detail: str = ""  # e.g. "front" for safety
    trail: tuple[Tick, ...] = field(default=())
    note: str = ""
    cycle_from: int | None = None  # a liveness counterexample: the tick the run repeats from, to its end
    cycle: tuple[int, ...] = ()  # the instructions it repeats, in order


def tools() -> tuple[str, str]:
    spin, cc = shutil.which("spin"), shutil.which("gcc") or shutil.which("cc")
    if not spin or not cc:
        raise ToolMissing(MISSING)
    return spin, cc


def _run(command: list[str], folder: Path, timeout: float) -> str:
    done = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=timeout)
    return done.stdout + done.stderr


def _numbers(output: str) -> tuple[int, float, float]:
    states = re.search(r"(\d+) states, stored", output)
    seconds = re.search(r"pan: elapsed time ([\d.e+-]+) seconds", output)
    memory = re.search(r"([\d.]+)\s+total actual memory usage", output)
    return (int(states.group(1)) if states else 0, float(seconds.group(1)) if seconds else 0.0,
            float(memory.group(1)) if memory else 0.0)


def _trail(spin: str, folder: Path, scales, timeout: float) -> tuple[tuple[Tick, ...], int | None, str, int | None,
                                                                   tuple[int, ...]]:
    """The counterexample SPIN left: ticks, the instruction it concerns, what failed, and (for a
    liveness trail) the tick from which it repeats and the instructions it repeats."""
    output = _run([spin, "-t", "-T", "model.pml"], folder, timeout)
    ticks: list[Tick] = []
    pending: list[int] = []
    at, detail = None, ""
    cycle: list[int] | None = None  # a liveness trail's lasso: the instructions it repeats
    cycle_from = None
    for line in output.splitlines():
        line = line.strip()
        if "START OF CYCLE" in line:
            cycle, cycle_from = [], len(ticks)
        elif line.startswith("@inst ") and cycle is not None:
            cycle.append(int(line.split()[1]))
        if line.startswith("@inst "):
            pending.append(int(line.split()[1]))
        elif line.startswith(("@tick ", "@start ")):
            fields = dict(part.split("=") for part in line.split()[1:])
            ticks.append(Tick(len(ticks), tuple(pending), scales.ahead.describe(int(fields["front"])),
                              scales.ahead.describe(int(fields["back"])), scales.side.describe(int(fields["pan"])),
                              MOTION_NAMES.get(int(fields["motion"]), "?"), PAN_NAMES.get(int(fields["pan_dir"]), "?"),
                              fields["ball"] == "1"))
            pending = []
        elif line.startswith("@fail "):
            words = line.split()
            if len(words) > 2 and words[2].lstrip("-").isdigit():
                at = int(words[2])
            detail = " ".join(words[3:])
    if pending:
        ticks.append(Tick(len(ticks), tuple(pending), "", "", "", "", "", False))
    if cycle:  # where the run goes round for ever: the first instruction of the repeated part
        at, detail = min(cycle), "cycle " + " ".join(str(i) for i in sorted(set(cycle)))
    return tuple(ticks), (at if at is not None and at >= 0 else None), detail, cycle_from, tuple(cycle or ())


def _search(spin: str, cc: str, folder: Path, model: str, time_limit: float, liveness: bool = False) -> str:
    """Write the model, have SPIN generate its verifier, compile it (-O0) and run it: pan's output.
    Raises ValueError when SPIN cannot read the model."""
    (folder / "model.pml").write_text(model, encoding="utf-8")
    generated = _run([spin, "-a", "model.pml"], folder, time_limit)
    if not (folder / "pan.c").exists():
        raise ValueError(f"SPIN could not read the model: {generated[-300:]}")
    flags = [] if liveness else ["-DSAFETY"]
    _run([cc, "-O0", f"-DMEMLIM={MEMORY_MB}", *flags, "-o", "pan", "pan.c"], folder, time_limit)
    return _run(["./pan", f"-m{MAX_DEPTH}", *(["-a"] if liveness else [])], folder, time_limit)


def _incomplete(output: str) -> bool:
    return "max search depth too small" in output or "out of memory" in output.lower()


def check(instructions: Sequence[InstructionLike], prop: str, environment: str = "static", ltl: str | None = None,
          time_limit: float = 60.0) -> Result:
    """One property under one environment."""
    spin, cc = tools()
    name = "ltl" if ltl is not None else prop
    liveness = ltl is not None or prop == "termination"
    with tempfile.TemporaryDirectory(prefix="nlgraph-prove-") as tmp:
        folder = Path(tmp)
        try:
            output = _search(spin, cc, folder, to_promela(instructions, environment, prop, ltl), time_limit,
                             liveness=liveness)
            states, seconds, memory = _numbers(output)
            if "errors: 0" in output:
                if _incomplete(output):
                    return Result(name, environment, "inconclusive", states, seconds, memory,
                                  note="the search ran out of depth or memory")
                return Result(name, environment, "holds", states, seconds, memory)
            if not re.search(r"errors: [1-9]", output):
                return Result(name, environment, "inconclusive", states, seconds, memory,
                              note="SPIN stopped without a verdict (budget)")
            if not liveness:  # the shortest trail: breadth-first, to the same error
                _run([cc, "-O0", f"-DMEMLIM={MEMORY_MB}", "-DSAFETY", "-DBFS", "-o", "pan_bfs", "pan.c"], folder,
                     time_limit)
                _run(["./pan_bfs", f"-m{MAX_DEPTH}"], folder, time_limit)
            trail, at, detail, cycle_from, cycle = _trail(spin, folder, levels_for(instructions, near=prop == "safety"),
                                                          time_limit)
            repeats = cycle_from is not None and cycle_from < len(trail)
            return Result(name, environment, "fails", states, seconds, memory, at, detail, trail,
                          cycle_from=cycle_from if repeats else None, cycle=cycle if repeats else ())
        except ValueError as unsupported:  # a test the model cannot express, or a model SPIN rejects
            return Result(name, environment, "inconclusive", note=str(unsupported))
        except subprocess.TimeoutExpired:
            return Result(name, environment, "inconclusive", note=f"over the time budget of {time_limit:g} s")


@dataclass(frozen=True, slots=True)
class Dead:
    """An instruction no run reaches, and the test whose edge to it is never taken."""

    inst: int
    test: int  # the conditional instruction before it
    edge: str  # "true" | "false"
    loop_never_ends: bool


def dead_branches(instructions: Sequence[InstructionLike], environment: str = "static",
                  time_limit: float = 60.0) -> tuple[list[Dead], Result]:
    """The branches no run takes under the environment: a full search of the model without
    assertions, whose unreached statements SPIN lists. Each unreached region is reported once, at
    the edge that would enter it."""
    spin, cc = tools()
    with tempfile.TemporaryDirectory(prefix="nlgraph-prove-") as tmp:
        try:
            output = _search(spin, cc, Path(tmp), to_promela(instructions, environment, "reach"), time_limit)
        except ValueError as unsupported:
            return [], Result("reach", environment, "inconclusive", note=str(unsupported))
        except subprocess.TimeoutExpired:
            return [], Result("reach", environment, "inconclusive", note=f"over the time budget of {time_limit:g} s")
    states, seconds, memory = _numbers(output)
    if "errors: 0" not in output or _incomplete(output):
        return [], Result("reach", environment, "inconclusive", states, seconds, memory, note="the search was not complete")
    unreached = {int(k) for k in re.findall(r'"pc = (\d+)"', output.split("unreached in proctype mission", 1)[-1])}
    found = []
    for index, ins in enumerate(instructions):
        if index in unreached or ins["inst_type"] not in TESTS:
            continue
        for edge, target in (("true", ins["inst_next"]), ("false", ins["inst_fail_next"])):
            if target in unreached and target != index:
                found.append(Dead(target, index, edge, ins["inst_type"] in ("loop", "loop_wait") and edge == "false"))
    return found, Result("reach", environment, "holds", states, seconds, memory)


def prove(instructions: Sequence[InstructionLike], properties: Sequence[str] = PROPERTIES,
          environment: str = "static", ltl: str | None = None, time_limit: float = 60.0) -> list[Result]:
    """Every asked property; first a sanity run that must fail (else every "holds" would be
    vacuous: the environment would allow no run at all)."""
    sanity = check(instructions, "sanity", environment, time_limit=time_limit)
    if sanity.status != "fails":
        return [Result("sanity", environment, "inconclusive",
                       note=sanity.note or "the model allows no run at all, so nothing can be proved about it")]
    results = [check(instructions, prop, environment, time_limit=time_limit) for prop in properties]
    if ltl is not None:
        results.append(check(instructions, "ltl", environment, ltl, time_limit))
    return results
