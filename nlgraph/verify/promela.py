"""An instruction graph as a Promela model for SPIN (`nlgraph prove`, `nlgraph export --promela`).

One process runs the instructions as the message broker does: in one control tick it executes
instructions until a RUN waits for its nodes, a loop_wait holds, or a jump goes back (a loop's
next pass); time passes only there, as an `env_tick` in which the environment may change the
readings. Distances are not numbers but *levels*: the thresholds the mission compares against
(with the sensors' range, 0, the safety distance and ±0.5 around an `equal`) cut the line into
open intervals (even levels) and the thresholds themselves (odd levels); a reading is always an
open interval, a value set from a constant sits on its threshold. Two stored values in the same
interval may compare either way (the model chooses).

The environment is one of two models, named in every result:
- `static`: the world stands still. While the rover drives forward (or veers), its front reading
  stays, drops by at most one interval per tick (the intervals within 3 in above the stopping
  distance are 1 in wide: the rover covers at most 0.5 in a tick), or rises to any interval (a
  wall ends); the back
  reading may change freely; driving backward mirrors this. A turn may change every reading. A
  rover that stands still reads what it read. The pan reading changes only when the rover moves
  or the pan head has turned; the camera's `ball_seen` likewise.
- `free`: any reading, any tick.

Properties (each model carries only the assertions of the one asked for):
- `safety`: the rover never drives toward something closer than its stopping distance, i.e. the
  program never relies on the broker's safety stop (turns in place are not driving);
- `pan`: a GET of the left or right distance happens only while the pan head faces that side;
- `measured`: every stored distance is measured before a test reads it;
- `termination`: every run ends, under the assumptions of `termination_formula` (an LTL property
  checked like `ltl`, with the nodes' answers bounded to WAIT_BOUND ticks);
- `ltl`: a user formula over the propositions in PROPOSITIONS, as they stand at each tick (the
  instructions between two ticks run at once, as in the broker);
- `sanity`: fails as soon as the program runs a tick or ends, so that a model whose environment
  allows nothing at all cannot make every property hold vacuously;
- `reach`: no assertion at all: a full search whose unreached statements are the instructions no
  run ever reaches (dead branches, loops that never end).
The model prints `@tick` and `@inst` lines, so a SPIN trail replays as a table of ticks.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from nlgraph.conditions import comparisons, compound_kind
from nlgraph.instruction import InstructionLike, awaited, source_of, starts_timer, stops_by_itself
from nlgraph.vocabulary import DEFAULT_SPEED, SENSOR_RANGE, TIMER_PREFIX, TOP_SPEED

ENVIRONMENTS = ("static", "free")
PROPERTIES = ("safety", "pan", "measured", "termination")
SENSOR_MIN, SENSOR_MAX = SENSOR_RANGE
DECELERATION, SAFETY_MARGIN, SENSOR_LATENCY = 40.0, 2.0, 0.1  # as the sim's rover and broker
NEAR_STEPS = 3  # 1-inch intervals above the stopping distance
MOTIONS = {"STOPPED": 0, "FORWARD": 1, "BACKWARD": 2, "TURNING": 3, "VEER": 4}
PANS = {"center": 0, "left": 1, "right": 2}
STRAIGHT = ("forward", "backward", "veer_left", "veer_right")
TESTS = ("check", "check_alt", "loop", "loop_wait")
DISTANCE_NAMES = {"forward_distance": "front", "back_distance": "back", "left_distance": "v_left",
                  "right_distance": "v_right", "measurement_value": "v_meas"}
STORED = {"left_distance": "m_left", "right_distance": "m_right"}
PROPOSITIONS = {  # for `--ltl`: name -> Promela expression (docs/verify.md)
    "driving": "(motion == FORWARD || motion == VEER || motion == BACKWARD)",
    "turning": "(motion == TURNING)",
    "stopped": "(motion == STOPPED)",
    "front_close": "(front < SAFE)",
    "back_close": "(back < SAFE)",
    "ball_seen": "(ball)",
    "pan_left": "(pan_dir == 1)",
    "pan_right": "(pan_dir == 2)",
    "ended": "(pc == -1)",
    "waiting": "(waiting)",
    "ball_tested": "(tested_ball)",
    "ball_tested_seen": "(saw_ball)",
    "driving_clear": "(((motion == FORWARD || motion == VEER) && front >= SAFE) || (motion == BACKWARD && back >= SAFE))",
    "timer_pending": "(timer_pending)",
}
LTL_WORDS = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")
# Termination under stated assumptions (docs/verify.md): the nodes answer within WAIT_BOUND ticks
# (in the model, not the formula: SPIN's LTL translation of four fairness conjuncts takes minutes),
# and, as fairness in the formula, each only where the mission can need it: the world is bounded
# (the rover cannot drive for ever with room ahead), a camera the program keeps testing shows the
# ball at some of those tests, every timer expires.
WAIT_BOUND = 3
FAIRNESS = {"drives": "([]<> !driving_clear)", "ball": "(([]<> ball_tested) -> ([]<> ball_tested_seen))",
            "timers": "([]<> !timer_pending)"}


def termination_formula(instructions: Sequence[InstructionLike]) -> str:
    """`<> ended` under the fairness assumptions this mission can need."""
    needs = {"drives": bool(_motions(instructions) & set(STRAIGHT)),
             "ball": "ball_seen" in _tested_names(instructions),
             "timers": any(starts_timer(ins) for ins in instructions)}
    assumed = [FAIRNESS[k] for k, needed in needs.items() if needed]
    return f"({' && '.join(assumed)}) -> <> ended" if assumed else "<> ended"


def stopping_distance(speed_percent: float) -> float:
    """The distance the broker's safety stop needs at this speed setting (nlgraph/sim/broker.py)."""
    v = TOP_SPEED * speed_percent / 100.0
    return SAFETY_MARGIN + v * SENSOR_LATENCY + v * v / (2 * DECELERATION)


@dataclass(frozen=True, slots=True)
class Levels:
    """The thresholds, and the level of a value among them (see the module docstring)."""

    thresholds: tuple[float, ...]

    def of(self, value: float) -> int:
        for k, t in enumerate(self.thresholds):
            if value == t:
                return 2 * k + 1
            if value < t:
                return 2 * k
        return 2 * len(self.thresholds)

    def within(self, width: float) -> int:
        """How many levels apart two values at most `width` apart can be (for `equal`, which the
        broker reads within ±0.5)."""
        t = self.thresholds
        most = max((sum(1 for u in t if v <= u <= v + width) for v in t), default=0)
        return 2 * most + 1

    def describe(self, level: int) -> str:
        t = self.thresholds
        if level % 2:
            return f"{t[level // 2]:g} in"
        k = level // 2
        low = f"{t[k - 1]:g}" if k > 0 else "-inf"
        high = f"{t[k]:g}" if k < len(t) else "inf"
        return f"{low}–{high} in"


def _tested(instructions: Sequence[InstructionLike]) -> Iterator[dict]:
    """Every simple comparison the program's tests make."""
    for ins in instructions:
        if ins["inst_type"] in TESTS:
            yield from comparisons(ins["parameters"])


def _tested_names(instructions: Sequence[InstructionLike]) -> set[str]:
    return {name for c in _tested(instructions) for name in (c["param_1"], c["param_2"]) if isinstance(name, str)}


def _motions(instructions: Sequence[InstructionLike]) -> set:
    return {ins["movement"].get("direction") for ins in instructions if isinstance(ins.get("movement"), dict)}


AHEAD = frozenset({"forward_distance", "back_distance"})  # the fixed sensors
SIDE = frozenset({"left_distance", "right_distance", "measurement_value"})  # the pan head's, and what is stored


@dataclass(frozen=True, slots=True)
class Scales:
    """Two level scales: the front and back readings on one, the pan reading and the stored values
    on the other (each only as fine as its own comparisons need; one shared scale when a mission
    compares or copies across them)."""

    ahead: Levels
    side: Levels
    safe: float
    speed: float  # the fastest speed setting the mission uses, in percent

    def of(self, name: str) -> Levels:
        return self.ahead if name in AHEAD or name in ("front", "back") else self.side


def levels_for(instructions: Sequence[InstructionLike], near: bool = True) -> Scales:
    """The distance thresholds of a program, and its safety distance (with the fine intervals
    above it when `near`: only the safety property needs them)."""
    base = {0.0, SENSOR_MIN, SENSOR_MAX}
    ahead, side = set(base), base | {20.0}  # 20: the measurement value before a SET
    speeds = [DEFAULT_SPEED]
    mixed = False
    for ins in instructions:
        params = ins["parameters"]
        if ins["inst_type"] in TESTS:
            for c in comparisons(params):
                first, second = c["param_1"], c["param_2"]
                if first not in DISTANCE_NAMES:
                    continue
                if isinstance(second, str) and second in DISTANCE_NAMES:
                    mixed |= (first in AHEAD) != (second in AHEAD)
                elif isinstance(second, (int, float)) and not isinstance(second, bool):
                    target = ahead if first in AHEAD else side
                    target.add(float(second))
                    if c["equality"] in ("equal", "not_equal"):
                        target.update((float(second) - 0.5, float(second) + 0.5))
        elif ins["inst_type"] == "set":
            name, value = params.get("set_param"), params.get("value")
            if name == "speed" and isinstance(value, (int, float)):
                speeds.append(float(value))
            elif name in DISTANCE_NAMES and isinstance(value, (int, float)):
                (ahead if name in AHEAD else side).add(float(value))
            elif name in DISTANCE_NAMES and value in DISTANCE_NAMES:
                mixed |= (name in AHEAD) != (value in AHEAD)
        movement = ins.get("movement")
        if isinstance(movement, dict) and isinstance(movement.get("speed"), (int, float)):
            speeds.append(float(movement["speed"]))
    safe = round(stopping_distance(max(speeds)), 3)  # the fastest the mission drives: conservative
    # 1-inch intervals just above the stopping distance: the rover covers at most 0.5 in a tick, so
    # "one interval a tick" does not let it jump from a guard's distance to a collision at once
    ahead.update(safe + k for k in range(NEAR_STEPS + 1 if near else 1))
    if near:  # where a move of D inches can end, from each threshold: a bounded move stays above it
        ahead.update(v - d for v in list(ahead) for d in move_lengths(instructions, max(speeds)) if v - d > 0)
    if mixed:
        ahead = side = ahead | side

    def scale(values: set[float]) -> Levels:
        return Levels(tuple(sorted(v for v in values if math.isfinite(v))))

    return Scales(scale(ahead), scale(side), safe, max(speeds))


def move_lengths(instructions: Sequence[InstructionLike], speed: float) -> set[float]:
    """How far each bounded straight move can go: its distance, or its time at the fastest speed."""
    lengths = set()
    for ins in instructions:
        movement = ins.get("movement")
        if not isinstance(movement, dict) or movement.get("direction") not in STRAIGHT:
            continue
        if isinstance(movement.get("distance"), (int, float)):
            lengths.add(float(movement["distance"]))
        elif movement.get("then_stop") and isinstance(ins.get("timer"), dict):
            lengths.add(round(float(ins["timer"]["time"]) * TOP_SPEED * speed / 100.0, 3))
    return lengths


class _Writer:
    def __init__(self, instructions: Sequence[InstructionLike], environment: str, prop: str, ltl: str | None,
                 wait_bound: int | None = None):
        self.instructions = instructions
        self.wait_bound = wait_bound  # the nodes answer within this many ticks (None: any number)
        # only the propositions the formula names are kept at each tick: each one more doubles the states
        words = set(LTL_WORDS.findall(ltl or ""))
        self.propositions = [name for name in PROPOSITIONS if name in words]
        self.environment = environment
        self.prop = prop
        self.ltl = ltl
        self.scales = levels_for(instructions, near=prop == "safety")
        self.safe = self.scales.safe
        self.lines: list[str] = []
        self.coins = 0
        self.timers = sorted({int(ins["timer"]["inst_count"]) for ins in instructions
                              if isinstance(ins.get("timer"), dict)} | {0})

    def emit(self, line: str = "") -> None:
        self.lines.append(line)

    # ---- values and tests
    def level(self, value: float, scale: str = "side") -> int:
        return self.scales.of(scale).of(float(value))

    def operand(self, name, scale: str = "side") -> tuple[str, bool]:
        """(Promela expression, whether it is a distance level); a constant is placed on the
        scale of the variable it meets."""
        if isinstance(name, bool):
            return ("true" if name else "false"), False
        if isinstance(name, (int, float)):
            return str(self.level(name, scale)), True
        if name in DISTANCE_NAMES:
            return DISTANCE_NAMES[name], True
        if name == "ball_seen":
            return "ball", False
        if name == "speed":
            return "speed", False
        if isinstance(name, str) and name.startswith(TIMER_PREFIX):
            return f"t_exp[{self.timers.index(int(name[len(TIMER_PREFIX):]))}]", False
        raise ValueError(f"the model checker does not know the variable `{name}`")

    def compare(self, c: dict) -> str:
        first, second, op = c["param_1"], c["param_2"], c["equality"]
        left, distance = self.operand(first)
        if first == "speed" and isinstance(second, (int, float)):
            right = str(int(round(float(second))))
            return f"({left} {_OPS[op]} {right})"
        if not distance:
            right, other_distance = self.operand(second)
            if first == "speed" or other_distance or op not in ("equal", "not_equal"):
                raise ValueError(f"the model checker cannot model the test `{first} {_OPS[op]} {second}` (it compares "
                                 "distances, true/false values and the speed with a number)")
            return f"({left} {'==' if op == 'equal' else '!='} {right})"
        if isinstance(second, (int, float)) and op in ("equal", "not_equal"):
            low, high = self.level(float(second) - 0.5, first), self.level(float(second) + 0.5, first)
            inside = f"({left} > {low} && {left} < {high})"
            return inside if op == "equal" else f"!{inside}"
        right, _ = self.operand(second, first)
        if isinstance(second, (int, float)):
            return f"({left} {_OPS[op]} {right})"
        # two stored values: in one open interval either may be larger; close enough, they may be equal
        coin = f"coin[{self.coins}]"
        self.coins += 1
        same = f"({left} == {right} && ({left} % 2) == 0)"
        near = self.scales.of(first).within(0.5)
        close = f"({left} - {right} <= {near} && {right} - {left} <= {near})"
        strict = {"less": f"({left} < {right} || ({same} && {coin}))",
                  "greater": f"({left} > {right} || ({same} && {coin}))",
                  "less_equal": f"({left} < {right} || ({left} == {right} && (({left} % 2) == 1 || {coin})))",
                  "greater_equal": f"({left} > {right} || ({left} == {right} && (({left} % 2) == 1 || {coin})))",
                  "equal": f"({close} && {coin})",
                  "not_equal": f"!({close} && {coin})"}
        return strict[op]

    def condition(self, params) -> str:
        kind = compound_kind(params)
        if kind is None:
            return self.compare(params)
        joiner = " && " if kind == "all" else " || "
        return "(" + joiner.join(self.condition(p) for p in params[kind] if isinstance(p, dict)) + ")"

    def test(self, index: int, params) -> str:
        """Assertions the test needs (measured property) and coins, then the condition."""
        first_coin = self.coins
        expression = self.condition(params)
        if self.prop == "measured":
            for c in comparisons(params):
                for name in (c["param_1"], c["param_2"]):
                    if isinstance(name, str) and name in STORED:
                        self.emit(f'  if :: !{STORED[name]} -> printf("@fail measured {index} {name}\\n"); '
                                  f"assert(false) :: else -> skip fi;")
        for k in range(first_coin, self.coins):
            self.emit(f"  if :: coin[{k}] = true :: coin[{k}] = false fi;")
        if {"ball_tested", "ball_tested_seen"} & set(self.propositions) and any("ball_seen" in (c["param_1"], c["param_2"]) for c in comparisons(params)):
            self.emit("  tested_ball = true; if :: ball -> saw_ball = true :: else -> skip fi;")
        return expression

    def length(self, ins: InstructionLike) -> float | None:
        lengths = move_lengths([ins], self.scales.speed)
        return next(iter(lengths)) if lengths else None

    def bound_for(self, reading: str, length: float) -> str:
        """`bound = ...`: the lowest level `reading` can reach during a move of `length` inches."""
        t = self.scales.ahead.thresholds
        options = []
        for level in range(0, 2 * len(t) + 1):
            if level % 2 and level != self.level(SENSOR_MAX, "front"):
                continue
            lowest = (t[level // 2 - 1] if level % 2 == 0 else t[level // 2]) if level > 0 else 0.0
            lowest_level = self.level(lowest - length, "front") if lowest - length > 0 else 0
            options.append(f":: {reading} == {level} -> bound = {lowest_level + lowest_level % 2}")
        return "  if " + " ".join(options) + " :: else -> bound = 0 fi;"

    def reset(self, first: int) -> str:
        """Clear the coins a test used, so they are not part of the state after it."""
        return "".join(f"coin[{k}] = false; " for k in range(first, self.coins))

    # ---- control
    def jump(self, source: int, target: int) -> None:
        """Go to `target`: a jump back waits for the next tick, as the broker's loop passes do."""
        if target == -1:
            self.emit("  goto FINISHED;")
        elif target <= source:
            self.emit(f"  env_tick(); goto I{target};")
        else:
            self.emit(f"  goto I{target};")

    def run(self, index: int, ins: InstructionLike) -> None:
        params = ins["parameters"]
        movement = ins.get("movement") if isinstance(ins.get("movement"), dict) else None
        pan = ins.get("pan") if isinstance(ins.get("pan"), dict) else None
        timer = ins.get("timer") if isinstance(ins.get("timer"), dict) else None
        if movement is not None:
            direction = movement.get("direction")
            motion = {"forward": "FORWARD", "backward": "BACKWARD", "veer_left": "VEER", "veer_right": "VEER",
                      "stop": "STOPPED"}.get(direction, "TURNING")
            self.emit(f"  motion = {motion}; last_move = {index}; bound = 0;")
            length = self.length(ins)
            if length is not None and self.prop == "safety":
                self.emit(self.bound_for("back" if direction == "backward" else "front", length))
        if timer is not None and starts_timer(ins):
            slot = self.timers.index(int(timer["inst_count"]))
            self.emit(f"  t_run[{slot}] = true; t_exp[{slot}] = false;")
        active = awaited(params)
        if not active:
            self.jump(index, ins["inst_next"])
            return
        # the nodes take at least one tick, and may take any number (at most wait_bound when it is
        # set); a pan head already facing where it is sent answers at the next tick
        again = f"goto W{index}" if self.wait_bound is None else f"waited < {self.wait_bound} -> waited++; goto W{index}"
        if self.wait_bound is not None:
            self.emit("  waited = 0;")
        # the pan head turns during the wait, so what the side sensor and the camera see changes
        # before the instructions after it read them (and not again after it has arrived)
        if pan is not None and pan.get("direction") in PANS:
            self.emit(f"  if :: pan_dir != {PANS[pan['direction']]} -> pan_moved = true :: else -> skip fi;")
        elif pan is not None:
            self.emit("  pan_moved = true;")
        self.emit(f"W{index}:")
        if "waiting" in self.propositions:
            self.emit("  waiting = true;")
        if active == ["pan"] and pan is not None and pan.get("direction") in PANS:
            self.emit(f"  env_tick(); if :: pan_dir == {PANS[pan['direction']]} -> skip :: else -> "
                      f"if :: skip :: {again} fi fi;")
        else:
            self.emit(f"  env_tick(); if :: skip :: {again} fi;")
        if self.wait_bound is not None:
            self.emit("  waited = 0;")
        if pan is not None and pan.get("direction") in PANS:
            self.emit(f"  pan_dir = {PANS[pan['direction']]};")
        if movement is not None and stops_by_itself(movement):
            self.emit("  motion = STOPPED; bound = 0;")
        if "waiting" in self.propositions:
            self.emit("  waiting = false;")
        target = ins["inst_next"]
        self.emit("  goto FINISHED;" if target == -1 else f"  goto I{target};")  # the wait was the tick

    def instruction(self, index: int, ins: InstructionLike) -> None:
        kind = ins["inst_type"]
        params = ins["parameters"]
        text = str(source_of(ins).get("text", "")).replace("*/", "* /")
        self.emit(f"I{index}: /* {kind}: {text} */")
        self.emit(f'  pc = {index}; printf("@inst {index}\\n");')
        if kind == "get":
            name = params.get("get_param")
            if name in STORED:
                side = name.split("_")[0]
                if self.prop == "pan":
                    self.emit(f'  if :: pan_dir != {PANS[side]} -> printf("@fail pan {index} {side}\\n"); assert(false) '
                              ":: else -> skip fi;")
                self.emit(f"  {DISTANCE_NAMES[name]} = pan; {STORED[name]} = true;")
            self.jump(index, ins["inst_next"])
        elif kind == "set":
            name, value = params.get("set_param"), params.get("value")
            if name == "speed":
                if isinstance(value, (int, float)):
                    self.emit(f"  speed = {int(round(float(value)))};")
            elif name in DISTANCE_NAMES:
                expression, _ = self.operand(value, name)
                self.emit(f"  {DISTANCE_NAMES[name]} = {expression};")
            self.jump(index, ins["inst_next"])
        elif kind == "run":
            self.run(index, ins)
        elif kind == "check_fin":
            self.jump(index, ins["inst_next"])
        elif kind == "loop_wait":
            first = self.coins
            expression = self.test(index, params)
            reset = self.reset(first)
            self.emit(f"  if :: {expression} -> {reset}env_tick(); goto I{index} :: else -> {reset}skip fi;")
            self.jump(index, ins["inst_fail_next"])
        else:  # check, check_alt, loop
            first = self.coins
            expression = self.test(index, params)
            reset = self.reset(first)
            self.emit(f"  if :: {expression} -> {reset}")
            self.jump(index, ins["inst_next"])
            self.emit(f"  :: else -> {reset}")
            self.jump(index, ins["inst_fail_next"])
            self.emit("  fi;")

    # ---- the environment
    def _uses(self) -> dict[str, bool]:
        """Which readings matter: the others stay fixed, so SPIN need not try their values."""
        names = _tested_names(self.instructions)
        motions = _motions(self.instructions)
        gets = {ins["parameters"].get("get_param") for ins in self.instructions if ins["inst_type"] == "get"}
        return {"front": "forward_distance" in names or bool(motions & {"forward", "veer_left", "veer_right"}),
                "back": "back_distance" in names or "backward" in motions,
                "pan": bool(gets & set(STORED)),
                "ball": "ball_seen" in names}

    def _reading_macro(self, name: str, scale: str) -> None:
        """READ_x(v): any reading the sensors can give, on that scale: an open interval between
        their range's ends, or their maximum (nothing seen)."""
        top, low = self.level(SENSOR_MAX, scale), self.level(SENSOR_MIN, scale) + 1
        self.emit(f"#define {name}(x) select(x : {low} .. {top}); if :: (x % 2 == 1 && x != {top}) -> x = x + 1 "
                  ":: else -> skip fi")

    def env(self) -> None:
        low = self.level(SENSOR_MIN, "front") + 1
        uses = self._uses()

        def reading(name: str) -> str:
            return f"{'READ_SIDE' if name == 'pan' else 'READ_AHEAD'}({name})" if uses[name] else "skip"

        ball = "if :: ball = true :: ball = false fi" if uses["ball"] else "skip"
        self._reading_macro("READ_AHEAD", "front")
        self._reading_macro("READ_SIDE", "pan")
        self.emit("inline env_tick() {")
        self.emit("  atomic {")
        if self.environment == "free":
            self.emit(f"    {reading('front')}; {reading('back')}; {reading('pan')}; {ball};")
        else:
            nearer = {name: (f"if :: skip :: {name} > {low} && {name} - 2 + ({name} % 2) >= bound -> "
                             f"{name} = {name} - 2 + ({name} % 2) :: READ_AHEAD(step); "
                             f"if :: step > {name} -> {name} = step :: else -> skip fi; step = 0 fi")
                      if uses[name] else "skip" for name in ("front", "back")}
            self.emit("    if")
            self.emit(f"    :: motion == FORWARD || motion == VEER -> {nearer['front']}; {reading('back')}")
            self.emit(f"    :: motion == BACKWARD -> {nearer['back']}; {reading('front')}")
            self.emit(f"    :: motion == TURNING -> {reading('front')}; {reading('back')}")
            self.emit("    :: else -> skip")
            self.emit("    fi;")
            self.emit(f"    if :: motion != STOPPED || pan_moved -> {reading('pan')}; {ball} :: else -> skip fi;")
        self.emit("    pan_moved = false;")
        for slot in range(len(self.timers)):
            self.emit(f"    if :: t_run[{slot}] -> if :: t_exp[{slot}] = true :: skip fi :: else -> skip fi;")
        self.emit("    skip")
        self.emit("  }")
        self.emit('  printf("@tick front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\\n", front, back, pan, motion, '
                  "pan_dir, ball);")
        if self.prop == "safety":
            self.emit('  if :: (motion == FORWARD || motion == VEER) && front < SAFE -> printf("@fail safety %d front\\n", '
                      "last_move); assert(false)")
            self.emit('  :: motion == BACKWARD && back < SAFE -> printf("@fail safety %d back\\n", last_move); assert(false)')
            self.emit("  :: else -> skip fi;")
        elif self.prop == "sanity":
            self.emit('  printf("@fail sanity\\n"); assert(false);')
        elif self.prop == "ltl":  # what a formula sees: the state at each tick, held until the next
            pending = " || ".join(f"(t_run[{slot}] && !t_exp[{slot}])" for slot in range(len(self.timers)))
            self.emit("  atomic { " + (f"timer_pending = {pending}; " if "timer_pending" in self.propositions else "")
                      + " ".join(f"seen_{name} = {PROPOSITIONS[name]};" for name in self.propositions)
                      + " tested_ball = false; saw_ball = false }")
        self.emit("}")

    def write(self) -> str:
        n = len(self.instructions)
        def shown(levels: Levels) -> str:
            return ", ".join(f"{t:g}" for t in levels.thresholds)

        self.emit(f"/* nlgraph model: environment {self.environment}, property {self.prop}; front and back as levels "
                  f"of {shown(self.scales.ahead)} in; the pan reading and stored values of {shown(self.scales.side)} "
                  f"in; safe distance {self.safe:g} in */")
        for name, value in MOTIONS.items():
            self.emit(f"#define {name} {value}")
        self.emit(f"#define SAFE {self.level(self.safe, 'front')}")
        body: list[str] = []
        saved, self.lines = self.lines, body
        for index, ins in enumerate(self.instructions):
            self.instruction(index, ins)
        self.lines = saved
        far, side_far = self.level(SENSOR_MAX, "front"), self.level(SENSOR_MAX, "pan")
        self.emit(f"byte front = {far}; byte back = {far}; byte pan = {side_far}; byte step;")
        self.emit(f"byte v_left = {self.level(0.0)}; byte v_right = {self.level(0.0)}; byte v_meas = {self.level(20.0)};")
        self.emit("bool m_left, m_right, ball, pan_moved; byte motion = STOPPED; byte pan_dir = 0; byte speed = 50;")
        self.emit(f"bool t_run[{len(self.timers)}]; bool t_exp[{len(self.timers)}]; bool coin[{max(1, self.coins)}];")
        self.emit(f"short pc = 0; short last_move = -1; byte bound = 0;  /* {n} instructions; bound: see bound_for */")
        if self.ltl is not None:
            self.emit("bool " + ", ".join(f"seen_{name}" for name in self.propositions) + ";")
            self.emit("bool waiting, tested_ball, saw_ball, timer_pending; byte waited;")
        self.env()
        if self.ltl is not None:
            for name in self.propositions:
                self.emit(f"#define {name} seen_{name}")
            self.emit(f"ltl user {{ {self.ltl} }}")
        self.emit("active proctype mission() {")
        uses = self._uses()
        # the camera may see the ball from the start, as the readings may be anything
        start_readings = "; ".join([f"{'READ_SIDE' if name == 'pan' else 'READ_AHEAD'}({name})"
                                    for name in ("front", "back", "pan") if uses[name]]
                                   + (["if :: ball = true :: ball = false fi"] if uses["ball"] else [])) or "skip"
        self.emit(f"  atomic {{ {start_readings} }}  /* the start: any readings */")
        self.emit('  printf("@start front=%d back=%d pan=%d motion=%d pan_dir=%d ball=%d\\n", front, back, pan, motion, '
                  "pan_dir, ball);")
        self.lines.extend(body)
        self.emit('FINISHED: pc = -1; printf("@end\\n");')
        if self.prop == "sanity":
            self.emit('  printf("@fail sanity\\n"); assert(false);')
        self.emit("  do :: env_tick() od  /* the program has ended; time goes on */" if self.ltl is not None else "  skip")
        self.emit("}")
        return "\n".join(self.lines) + "\n"


_OPS = {"less": "<", "greater": ">", "less_equal": "<=", "greater_equal": ">=", "equal": "==", "not_equal": "!="}


def to_promela(instructions: Sequence[InstructionLike], environment: str = "static", prop: str = "safety",
               ltl: str | None = None) -> str:
    """The Promela model of a verified instruction array under one environment, checking one
    property (`ltl` replaces the property by a user formula over PROPOSITIONS)."""
    if environment not in ENVIRONMENTS:
        raise ValueError(f"unknown environment `{environment}`; use {' or '.join(ENVIRONMENTS)}")
    if ltl is None and prop not in PROPERTIES + ("sanity", "reach"):
        raise ValueError(f"unknown property `{prop}`; use {', '.join(PROPERTIES)}")
    if prop == "termination" and ltl is None:
        return _Writer(instructions, environment, "ltl", termination_formula(instructions), WAIT_BOUND).write()
    return _Writer(instructions, environment, "ltl" if ltl is not None else prop, ltl).write()
