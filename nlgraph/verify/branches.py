"""Dead and always-taken branches with z3 (`nlgraph prove`): every path of a mission, each loop
unrolled a bounded number of passes per entry, executed symbolically, so a test whose edge no path
can take is found together with the tests that rule it out — "the true edge of I3 is never taken:
I2 requires left > 30, I3 requires left > 40".

Time passes as in the broker and the Promela model (nlgraph/verify/promela.py): where a RUN waits
for its nodes, a loop_wait holds, or a jump goes back; between two such ticks every reading is one
value. At a tick the world gives new readings as in the model's environments: under `static`, while
the rover moves (driving or turning) the front and back readings change — driving, the reading
ahead comes at most DRIVE_PER_TICK nearer in one tick (any amount in a longer wait), or goes any
way farther — and, while it moves or its pan head has turned, the side reading and the camera too;
standing still it reads what it read. Under `free` every reading may change at every tick.
Readings lie in the sensors' range (1–160 in). A GET stores the side reading it is given; a SET
stores its value; timers expire at some tick after they start and stay expired.

Paths that reach an instruction in the same state (the same discrete state, and the same
constraints on what the rest of the run can read) are explored once. To make that happen, what a
path knows is kept small: readings a tick replaced are eliminated (quantifiers), and what is left
about one reading alone is widened to an interval between the mission's own thresholds — the
Promela model's levels. Widening only forgets, so every edge reported never taken is never taken
in the model either (within the unrolling bound)."""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import z3

from nlgraph.conditions import comparisons, compound_kind, describe
from nlgraph.instruction import InstructionLike, awaited, source_of, starts_timer, stops_by_itself
from nlgraph.verify.promela import SENSOR_MAX, SENSOR_MIN, TESTS
from nlgraph.vocabulary import DRIVE_PER_TICK, TIMER_PREFIX

UNROLL = 3  # passes of each loop per entry
MAX_STATES = 200_000  # instruction visits before the search gives up (inconclusive)
SLOTS = ("front", "back", "pan", "ball", "left", "right", "meas")
STORED = {"left_distance": "left", "right_distance": "right", "measurement_value": "meas"}
READ = {"forward_distance": "front", "back_distance": "back", **STORED}
SHORT = {"forward_distance": "front", "back_distance": "back", "left_distance": "left", "right_distance": "right",
         "measurement_value": "measurement value", "ball_seen": "ball seen"}
OPS = {"less": "<", "greater": ">", "less_equal": "<=", "greater_equal": ">=", "equal": "=", "not_equal": "!="}
NEGATED = {"less": ">=", "greater": "<=", "less_equal": ">", "greater_equal": "<", "equal": "!=", "not_equal": "="}
MOTIONS = {"forward": "forward", "veer_left": "forward", "veer_right": "forward", "backward": "backward",
           "stop": "stopped"}  # what a movement does to the readings ahead; any other turns
VARIABLE = re.compile(r"\b[a-z]+_\d+\b")


@dataclass(frozen=True, slots=True)
class Edge:
    """An edge of a test that no explored path takes, though paths reach the test."""

    test: int
    edge: str  # "true" | "false"
    reasons: tuple[str, ...]  # the requirements that rule it out, e.g. "I2 requires left > 30"


@dataclass(frozen=True, slots=True)
class Branches:
    never: tuple[Edge, ...]
    complete: bool  # False: the budget ran out, and nothing is claimed
    unroll: int
    states: int
    seconds: float
    note: str = ""


@dataclass(frozen=True, slots=True)
class _State:
    """What a path knows at an instruction: the value in each slot (z3 terms), the rover's
    motion and pan head, and the tracked constraints (literal numbers) its tests added."""

    values: tuple  # one z3 term per SLOTS name
    timers: tuple = ()  # (instruction number, expired: z3 Bool term) for each started timer
    running: frozenset = frozenset()
    motion: str = "stopped"
    pan_dir: str = "center"
    pan_moved: bool = False
    speed: float = 50.0
    passes: tuple = ()  # (loop head, passes) for loops entered and not left
    literals: tuple = ()

    def get(self, slot: str):
        return self.values[SLOTS.index(slot)]

    def put(self, slot: str, term) -> _State:
        values = list(self.values)
        values[SLOTS.index(slot)] = term
        return replace(self, values=tuple(values))


@dataclass(frozen=True, slots=True)
class _Literal:
    """A requirement a test's edge adds to a path, and the variables it constrains."""

    expr: object  # z3 BoolRef
    labels: tuple[str, ...]  # e.g. ("I2 requires left > 30",); more when it sums up several
    names: frozenset


@dataclass
class _Search:
    instructions: Sequence[InstructionLike]
    environment: str
    unroll: int
    fresh_count: int = 0
    literals: list = field(default_factory=list)  # every _Literal, by number
    taken: set = field(default_factory=set)  # (test, edge) some path takes
    reached: set = field(default_factory=set)  # tests some path reaches
    reasons: dict = field(default_factory=dict)  # (test, edge) -> what ruled it out, first found
    seen: set = field(default_factory=set)  # keys of the states explored at join points
    answers: dict = field(default_factory=dict)  # canonical constraint set -> satisfiable
    numbers: dict = field(default_factory=dict)  # z3 expression id -> literal number
    found: dict = field(default_factory=dict)  # z3 expression id -> (the expression, its variables)
    eliminated: dict = field(default_factory=dict)  # constraints' shape -> what they say about the live ones
    hulls: dict = field(default_factory=dict)  # a constraint's shape on one reading -> (interval, exact)
    states: int = 0

    def __post_init__(self) -> None:
        self.heads = {t for i, ins in enumerate(self.instructions) for t in _targets(ins) if 0 <= t <= i}
        predecessors: dict[int, int] = {}
        for ins in self.instructions:
            for t in set(_targets(ins)):
                predecessors[t] = predecessors.get(t, 0) + 1
        self.joins = {t for t, n in predecessors.items() if n > 1} | self.heads
        self.grid = _grid(self.instructions)

    # ---- terms
    def fresh(self, slot: str):
        self.fresh_count += 1
        if slot in ("ball", "timer"):
            return z3.Bool(f"{slot}_{self.fresh_count}")
        return z3.Real(f"{slot}_{self.fresh_count}")

    def operand(self, name, state: _State):
        if isinstance(name, bool):
            return z3.BoolVal(name)
        if isinstance(name, (int, float)):
            return z3.RealVal(name)
        if name in READ:
            return state.get(READ[name])
        if name == "ball_seen":
            return state.get("ball")
        if name == "speed":
            return z3.RealVal(state.speed)
        if isinstance(name, str) and name.startswith(TIMER_PREFIX):
            number = name[len(TIMER_PREFIX):]
            return dict(state.timers).get(int(number) if number.isdigit() else -1, z3.BoolVal(False))
        return z3.RealVal(0)  # the broker's value of a name nothing stored

    def compare(self, c: dict, state: _State):
        left, right, op = self.operand(c["param_1"], state), self.operand(c["param_2"], state), c["equality"]
        if z3.is_bool(left) or z3.is_bool(right):  # the broker: true/false values only compare for (in)equality
            if not (z3.is_bool(left) and z3.is_bool(right)) or op not in ("equal", "not_equal"):
                return z3.BoolVal(False)
            return left == right if op == "equal" else left != right
        return {"less": left < right, "greater": left > right, "less_equal": left <= right,
                "greater_equal": left >= right, "equal": z3.And(left - right < 0.5, right - left < 0.5),
                "not_equal": z3.Or(left - right >= 0.5, right - left >= 0.5)}[op]

    def condition(self, params: dict, state: _State):
        kind = compound_kind(params)
        if kind is None:
            return self.compare(params, state)
        parts = [self.condition(p, state) for p in params[kind] if isinstance(p, dict)]
        return z3.And(*parts) if kind == "all" else z3.Or(*parts)

    # ---- constraints
    def literal(self, expr, *labels: str) -> int:
        """The number of the literal for `expr` (one per expression: a test repeated on unchanged
        readings adds nothing new to a path)."""
        number = self.numbers.get(expr.get_id())
        if number is None:
            number = self.numbers[expr.get_id()] = len(self.literals)
            self.literals.append(_Literal(expr, labels, self.names(expr)))
        return number

    def component(self, numbers: tuple, names: frozenset) -> tuple:
        """The literals among `numbers` that constrain `names`, directly or through each other."""
        chosen: list[int] = []
        reached, grown = set(names), True
        while grown:
            grown = False
            for number in numbers:
                if number not in chosen and self.literals[number].names & reached:
                    chosen.append(number)
                    reached |= self.literals[number].names
                    grown = True
        return tuple(sorted(chosen))

    def prune(self, state: _State) -> _State:
        """Keep what constrains values the slots hold, in a canonical form, so that what the rest
        of the run can read stays small and two paths that know the same about it meet: readings a
        tick replaced are eliminated (z3's quantifier elimination), and what is known about one
        reading alone becomes one interval."""
        live: frozenset = frozenset().union(*(self.names(t) for t in (*state.values, *(t for _, t in state.timers))))
        numbers = self.component(state.literals, live)
        kept = [n for n in numbers if self.literals[n].names <= live]
        stale = [n for n in numbers if self.literals[n].names - live]
        if stale:
            labels = tuple(dict.fromkeys(label for n in stale for label in self.literals[n].labels))
            summary = self.eliminate([self.literals[n].expr for n in stale], live)
            kept += [self.literal(part, *labels) for part in _conjuncts(summary) if not z3.is_true(part)]
        return replace(state, literals=self.intervals(kept))

    def eliminate(self, exprs: list, live: frozenset):
        """What `exprs` say about the `live` variables alone (∃ the others in the sensors' range),
        each reading's part weakened to the mission's thresholds: a bound that drifts tick by tick
        (30, 28.56, 27.12 … in) would make every path's state new, and on the thresholds' grid it
        settles, as the Promela model's levels do."""
        variables = list(dict.fromkeys(v for e in exprs for v in self.variables(e)))
        placeholders = [z3.Const(f"v{k}", v.sort()) for k, v in enumerate(variables)]
        shaped = [z3.substitute(e, *zip(variables, placeholders, strict=True)) for e in exprs]
        dead = tuple(k for k, v in enumerate(variables) if str(v) not in live)
        key = (tuple(e.sexpr() for e in shaped), tuple(str(p.sort()) for p in placeholders), dead)
        if key not in self.eliminated:
            ranges = [z3.And(placeholders[k] >= SENSOR_MIN, placeholders[k] <= SENSOR_MAX) for k in dead
                      if z3.is_real(placeholders[k])]
            goal = z3.Goal()
            goal.add(z3.Exists([placeholders[k] for k in dead], z3.And(*shaped, *ranges)))
            parts = []
            for part in _conjuncts(z3.simplify(z3.Tactic("qe2")(goal).as_expr())):
                alone = _variables(part)
                parts.append(self.hull(part, alone[0])[0] if len(alone) == 1 and z3.is_real(alone[0]) else part)
            self.eliminated[key] = _all(parts)
        return z3.substitute(self.eliminated[key], *zip(placeholders, variables, strict=True))

    def intervals(self, numbers: list) -> tuple:
        """The literals about one reading alone joined into one, where that one interval says
        exactly what they said (a `not equal` leaves a hole, and stays as it is)."""
        alone: dict[str, list[int]] = {}
        result = []
        for n in numbers:
            variables = self.variables(self.literals[n].expr)
            if len(variables) == 1 and z3.is_real(variables[0]):
                alone.setdefault(str(variables[0]), []).append(n)
            else:
                result.append(n)
        for group in alone.values():
            if len(group) == 1:
                result += group
                continue
            x = self.variables(self.literals[group[0]].expr)[0]
            interval, exact = self.hull(z3.And(*(self.literals[n].expr for n in group)), x)
            if not exact:
                result += group
            elif not z3.is_true(interval):
                labels = tuple(dict.fromkeys(label for n in group for label in self.literals[n].labels))
                result.append(self.literal(interval, *labels))
        return tuple(sorted(set(result)))

    def hull(self, about, x) -> tuple:
        """(the smallest interval between the mission's thresholds that holds all `about` allows
        of reading `x`, whether it is exactly `about`); worked out once per shape."""
        v = z3.Real("v")
        shaped = z3.substitute(about, (x, v))
        key = shaped.sexpr()
        if key not in self.hulls:
            solver = z3.Solver()
            solver.add(shaped, v >= SENSOR_MIN, v <= SENSOR_MAX)

            def implied(bound) -> bool:
                return solver.check(z3.Not(bound)) == z3.unsat

            grid = self.grid
            low = _last(grid, lambda g: implied(v >= g))  # the grid is sorted, the bound monotone
            high = _first(grid, lambda g: implied(v <= g))
            parts = []
            if low is not None and not (low == SENSOR_MIN and not implied(v > low)):
                parts.append(v > low if implied(v > low) else v >= low)
            if high is not None and not (high == SENSOR_MAX and not implied(v < high)):
                parts.append(v < high if implied(v < high) else v <= high)
            interval = _all(parts)
            exact = z3.Solver()
            exact.add(interval, v >= SENSOR_MIN, v <= SENSOR_MAX, z3.Not(shaped))
            self.hulls[key] = (interval, exact.check() == z3.unsat)
        interval, exact = self.hulls[key]
        return z3.substitute(interval, (v, x)), exact

    def names(self, term) -> frozenset:
        return frozenset(str(v) for v in self.variables(term))

    def variables(self, term) -> tuple:
        # the entry holds the term itself: z3 reuses the id of an expression that has been freed
        entry = self.found.get(term.get_id())
        if entry is None:
            entry = self.found[term.get_id()] = (term, tuple(_variables(term)))
        return entry[1]

    def solve(self, numbers: tuple):
        """A solver holding the literals `numbers` (each tracked) and the sensors' range; its verdict."""
        solver = z3.Solver()
        readings = set()
        for number in numbers:
            literal = self.literals[number]
            solver.assert_and_track(literal.expr, z3.Bool(f"literal_{number}"))
            readings |= {v for v in self.variables(literal.expr) if z3.is_real(v)}
        if readings:
            solver.assert_and_track(z3.And(*(z3.And(v >= SENSOR_MIN, v <= SENSOR_MAX) for v in readings)),
                                    z3.Bool("sensor_range"))
        return solver, solver.check()

    def feasible(self, state: _State, number: int) -> bool:
        """Whether the path can take the edge that adds literal `number`."""
        numbers = self.component(state.literals, self.literals[number].names) + (number,)
        key = _canonical([self.literals[n].expr for n in numbers])
        if key not in self.answers:
            self.answers[key] = self.solve(numbers)[1] == z3.sat
        return self.answers[key]

    def core(self, state: _State, number: int) -> tuple[str, ...]:
        numbers = self.component(state.literals, self.literals[number].names) + (number,)
        solver, _ = self.solve(numbers)
        core = {str(c) for c in solver.unsat_core()}
        reasons = list(dict.fromkeys(label for n in numbers if f"literal_{n}" in core for label in self.literals[n].labels))
        if "sensor_range" in core:
            reasons.append(f"the sensors read {SENSOR_MIN:g}–{SENSOR_MAX:g} in")
        return tuple(reasons)

    # ---- time
    def tick(self, state: _State, once: bool = True) -> _State:
        """Time passes: one control tick (`once`), or a wait of any length. Driving, a new
        reading ahead is at most DRIVE_PER_TICK nearer per tick than the last (or any farther)."""
        free = self.environment == "free"
        ahead = {"forward": "front", "backward": "back"}.get(state.motion)
        for slot in ("front", "back"):
            if free or state.motion != "stopped":
                old, new = state.get(slot), self.fresh(slot)
                state = state.put(slot, new)
                if slot == ahead and once and not free:
                    number = self.literal(new >= old - DRIVE_PER_TICK,
                                          f"driving, the {slot} reading nears by at most {DRIVE_PER_TICK:g} in a tick")
                    state = replace(state, literals=state.literals + (number,))
        for slot in ("pan", "ball"):
            if free or state.motion != "stopped" or state.pan_moved:
                state = state.put(slot, self.fresh(slot))
        timers = tuple((n, z3.Or(term, self.fresh("timer")) if n in state.running else term) for n, term in state.timers)
        return self.prune(replace(state, timers=timers, pan_moved=False))

    def enter(self, pc: int, state: _State) -> _State | None:
        """Count a pass of a loop head; None when the loop has had its passes for this entry."""
        if pc not in self.heads:
            return state
        passes = dict(state.passes)
        passes[pc] = passes.get(pc, 0) + 1
        if passes[pc] > self.unroll + 1:
            return None
        return replace(state, passes=tuple(sorted(passes.items())))

    def leave(self, loop: int, target: int, state: _State) -> _State:
        """A loop's exit: its passes (and those of loops inside it) start again at its next entry."""
        end = target if target > loop else len(self.instructions)
        return replace(state, passes=tuple((h, n) for h, n in state.passes if not loop <= h < end))

    def go(self, source: int, target: int, state: _State) -> tuple[int, _State]:
        """A jump; one back waits for the next tick, as the broker's loop passes do."""
        if 0 <= target <= source:
            state = self.tick(state)
        return target, state

    # ---- the search
    def key(self, pc: int, state: _State) -> tuple:
        """The state as far as the rest of the run can tell, with variables named by where they are held."""
        terms = [*state.values, *(t for _, t in state.timers)]
        texts = _canonical(terms + [self.literals[n].expr for n in state.literals])
        return (pc, texts[:len(terms)], tuple(sorted(texts[len(terms):])), tuple(n for n, _ in state.timers),
                state.running, state.motion, state.pan_dir, state.pan_moved, state.speed, state.passes)

    def decide(self, pc: int, ins: InstructionLike, state: _State, stack: list) -> None:
        cond = z3.simplify(self.condition(ins["parameters"], state))
        self.reached.add(pc)
        text = describe(ins["parameters"], _show)
        line = source_of(ins).get("line")
        where = f"I{pc} (line {line})" if line else f"I{pc}"
        for edge, expr, target in (("true", cond, ins["inst_next"]),
                                   ("false", z3.simplify(z3.Not(cond)), ins["inst_fail_next"])):
            requirement = f"{where} requires {_requirement(ins, edge, text)}"
            if z3.is_false(expr):
                self.reasons.setdefault((pc, edge), (f"{requirement}, which cannot hold here",))
                continue
            child = state
            if not z3.is_true(expr):
                number = self.literal(expr, requirement)
                if number not in state.literals:
                    if not self.feasible(state, number):
                        if (pc, edge) not in self.reasons:
                            self.reasons[(pc, edge)] = self.core(state, number)
                        continue
                    child = replace(state, literals=state.literals + (number,))
            self.taken.add((pc, edge))
            if ins["inst_type"] == "loop_wait" and edge == "true":
                stack.append((pc, self.tick(child)))
                continue
            if ins["inst_type"] in ("loop", "loop_wait") and edge == "false":
                child = self.leave(pc, target, child)
            stack.append(self.go(pc, target, child))

    def run(self, pc: int, state: _State, stack: list, deadline: float) -> bool:
        """One path's straight-line part from `pc`, up to its next test; False when out of budget."""
        while pc != -1:
            self.states += 1
            if self.states > MAX_STATES or time.monotonic() > deadline:
                return False
            entered = self.enter(pc, state)
            if entered is None:
                return True
            state = entered
            if pc in self.joins:
                state = self.prune(state)
                key = self.key(pc, state)
                if key in self.seen:
                    return True
                self.seen.add(key)
            ins = self.instructions[pc]
            kind, params = ins["inst_type"], ins["parameters"]
            if kind in TESTS:
                self.decide(pc, ins, state, stack)
                return True
            if kind == "get" and params.get("get_param") in ("left_distance", "right_distance"):
                state = state.put(STORED[params["get_param"]], state.get("pan"))
            elif kind == "set":
                state = self.set(params, state)
            elif kind == "run":
                pc, state = self.start(pc, ins, state)
                continue
            pc, state = self.go(pc, ins["inst_next"], state)
        return True

    def set(self, params: dict, state: _State) -> _State:
        name, value = params.get("set_param"), params.get("value")
        if name == "speed" and isinstance(value, (int, float)) and not isinstance(value, bool):
            return replace(state, speed=float(value))
        if name in STORED:
            return state.put(STORED[name], self.operand(value, state))
        return state

    def start(self, pc: int, ins: InstructionLike, state: _State) -> tuple[int, _State]:
        """A RUN: its motion starts, its timer runs; when it waits for its nodes, a tick passes."""
        params = ins["parameters"]
        movement = ins.get("movement") if isinstance(ins.get("movement"), dict) else None
        pan = ins.get("pan") if isinstance(ins.get("pan"), dict) else None
        timer = ins.get("timer") if isinstance(ins.get("timer"), dict) else None
        if movement is not None:
            state = replace(state, motion=MOTIONS.get(movement.get("direction"), "turning"))
        if timer is not None and starts_timer(ins):
            timers = dict(state.timers)
            timers[int(timer["inst_count"])] = z3.BoolVal(False)
            state = replace(state, timers=tuple(sorted(timers.items(), key=lambda kv: kv[0])),
                            running=state.running | {int(timer["inst_count"])})
        active = awaited(params)
        if not active:
            return self.go(pc, ins["inst_next"], state)
        # a pan head already facing its side answers at the next tick; anything else may take longer
        once = active == ["pan"] and pan is not None and pan.get("direction") == state.pan_dir
        if pan is not None and pan.get("direction") != state.pan_dir:
            state = replace(state, pan_moved=True)
        state = self.tick(state, once)
        if pan is not None:
            state = replace(state, pan_dir=str(pan.get("direction")))
        if movement is not None and stops_by_itself(movement):
            state = replace(state, motion="stopped")
        return ins["inst_next"], state  # the wait was the tick

    def search(self, deadline: float) -> bool:
        initial = _State(values=tuple(self.fresh(s) if s in ("front", "back", "pan", "ball") else
                                      z3.RealVal(20 if s == "meas" else 0) for s in SLOTS))
        stack: list = [(0 if self.instructions else -1, initial)]
        while stack:
            pc, state = stack.pop()
            if not self.run(pc, state, stack, deadline):
                return False
        return True


def _targets(ins: InstructionLike) -> tuple[int, ...]:
    if ins["inst_type"] in TESTS:
        return (ins["inst_next"], ins["inst_fail_next"])
    return (ins["inst_next"],)


def _grid(instructions: Sequence[InstructionLike]) -> tuple[float, ...]:
    """The distances a mission's tests and SETs name, half an inch either side (as `equal` reads),
    and the sensors' range."""
    values = {SENSOR_MIN, SENSOR_MAX}
    for ins in instructions:
        params = ins["parameters"]
        numbers = [params.get("value")] if ins["inst_type"] == "set" else []
        if ins["inst_type"] in TESTS:
            numbers += [c["param_2"] for c in comparisons(params)]
        for n in numbers:
            if isinstance(n, (int, float)) and not isinstance(n, bool):
                values.update((float(n) - 0.5, float(n), float(n) + 0.5))
    return tuple(sorted(values))


def _last(grid: tuple, holds) -> float | None:
    """The last grid value for which `holds` (true up to some point, then false), by bisection."""
    lo, hi = 0, len(grid)
    while lo < hi:
        mid = (lo + hi) // 2
        if holds(grid[mid]):
            lo = mid + 1
        else:
            hi = mid
    return grid[lo - 1] if lo else None


def _first(grid: tuple, holds) -> float | None:
    """The first grid value for which `holds` (false up to some point, then true), by bisection."""
    lo, hi = 0, len(grid)
    while lo < hi:
        mid = (lo + hi) // 2
        if holds(grid[mid]):
            hi = mid
        else:
            lo = mid + 1
    return grid[lo] if lo < len(grid) else None


def _all(parts: list):
    """The conjunction, written as simply as it can be (one shape for one meaning, for the keys)."""
    return parts[0] if len(parts) == 1 else z3.And(*parts) if parts else z3.BoolVal(True)


def _conjuncts(term) -> list:
    return list(term.children()) if z3.is_and(term) else [term]


def _variables(term) -> list:
    found, stack, done = [], [term], set()
    while stack:
        t = stack.pop()
        if t.get_id() in done:
            continue
        done.add(t.get_id())
        if z3.is_const(t) and t.decl().kind() == z3.Z3_OP_UNINTERPRETED:
            found.append(t)
        stack.extend(t.children())
    return found


def _canonical(terms: list) -> tuple[str, ...]:
    """The terms as text, their variables renamed in order of first appearance: two paths that
    hold the same constraints on differently numbered readings read the same."""
    names: dict[str, str] = {}
    texts = []
    for term in terms:
        text = term.sexpr()
        texts.append(VARIABLE.sub(lambda m: names.setdefault(m.group(0), f"v{len(names)}"), text))
    return tuple(texts)


def _show(c: dict, ops: dict = OPS) -> str:
    second = c["param_2"]
    shown = SHORT.get(second, second) if isinstance(second, str) else (str(second).lower() if isinstance(second, bool)
                                                                         else f"{second:g}")
    return f"{SHORT.get(c['param_1'], c['param_1'])} {ops.get(c['equality'], c['equality'])} {shown}"


def _requirement(ins: InstructionLike, edge: str, text: str) -> str:
    if edge == "true":
        return text
    params = ins["parameters"]
    return _show(params, NEGATED) if compound_kind(params) is None else f"not ({text})"


def branches(instructions: Sequence[InstructionLike], environment: str = "static", unroll: int = UNROLL,
             time_limit: float = 60.0) -> Branches:
    """Every test's edges that no path takes, each loop unrolled `unroll` passes per entry, under
    the environment; with the requirements that rule each one out (z3's unsat core)."""
    started = time.monotonic()
    search = _Search(instructions, environment, unroll)
    try:
        complete = search.search(started + time_limit)
    except z3.Z3Exception as problem:  # a formula z3 cannot take: claim nothing rather than fail
        return Branches((), False, unroll, search.states, time.monotonic() - started, f"z3 stopped: {problem}")
    seconds = time.monotonic() - started
    if not complete:
        note = (f"over the time budget of {time_limit:g} s" if time.monotonic() - started >= time_limit
                else f"more than {MAX_STATES:,} states")
        return Branches((), False, unroll, search.states, seconds, note)
    never = []
    for pc in sorted(search.reached):
        kind = instructions[pc]["inst_type"]
        for edge in ("true", "false"):
            # a loop's exit within a few passes says nothing about later ones: SPIN's full search
            # reports loops that never end
            if (pc, edge) in search.taken or (kind in ("loop", "loop_wait") and edge == "false"):
                continue
            never.append(Edge(pc, edge, search.reasons.get((pc, edge), ())))
    return Branches(tuple(never), True, unroll, search.states, seconds)
