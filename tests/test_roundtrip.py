"""Property tests: random programs as IR → English with random synonyms from the lexicon →
compile → the same IR. Every generated program also lowers to a graph that passes the
structural checks."""

import dataclasses

from hypothesis import given, settings, strategies as st

from nlgraph.compiler import compile_mission, front_end
from nlgraph.diagnostics import Source
from nlgraph.grammar.lexicon import load_lexicon
from nlgraph.ir import nodes as ir
from nlgraph.ir.english import to_english, writable
from nlgraph.verify import verify_instructions

LEXICON = load_lexicon()
amounts = st.integers(1, 400).map(lambda n: n / 2)
distances = st.sampled_from(["left_distance", "right_distance", "forward_distance", "back_distance",
                             "measurement_value"])

speeds = st.one_of(st.none(), st.sampled_from([25.0, 50.0, 100.0, 30.0, 75.0]))

actions = st.one_of(
    st.builds(ir.Move, st.sampled_from(["forward", "backward"])),
    st.builds(lambda d, i, v: ir.Move(d, inches=i, speed=v), st.sampled_from(["forward", "backward"]),
              st.integers(1, 20).map(lambda n: 12.0 * n), speeds),
    st.builds(lambda d, a, v: ir.Turn(d, degrees=a, speed=v), st.sampled_from(["left", "right"]), amounts, speeds),
    st.builds(lambda d, s: ir.Veer(d, seconds=s), st.sampled_from(["left", "right"]), amounts),
    st.builds(lambda s: ir.Stop(seconds=s), amounts),
    st.builds(lambda d, s: ir.Move(d, seconds=s), st.sampled_from(["forward", "backward"]), amounts),
    st.builds(lambda d, i: ir.Move(d, inches=i), st.sampled_from(["forward", "backward"]), amounts),
    st.builds(ir.Turn, st.sampled_from(["left", "right"])),
    st.builds(lambda d, a: ir.Turn(d, degrees=a), st.sampled_from(["left", "right"]), amounts),
    st.just(ir.Turn("around", degrees=180.0)),
    st.builds(lambda d, s: ir.Turn(d, seconds=s), st.sampled_from(["left", "right"]), amounts),
    st.builds(ir.Veer, st.sampled_from(["left", "right"])),
    st.builds(ir.Pan, st.sampled_from(["left", "right", "up", "down", "center"])),
    st.just(ir.Stop()),
    st.builds(ir.Wait, amounts),
    st.builds(lambda v: ir.Get(ir.Var(v)), st.sampled_from(["left_distance", "right_distance", "forward_distance",
                                                            "back_distance", "speed"])),
    st.builds(lambda n: ir.SetVar(ir.Var("speed"), ir.Number(float(n), None)), st.integers(0, 100)),
    st.builds(lambda v: ir.SetVar(ir.Var("measurement_value"), ir.Var(v)), distances),
    st.builds(lambda n: ir.SetVar(ir.Var("measurement_value"), ir.Number(n, "in")), amounts),
    st.just(ir.MacroAction("avoid", ())),
    st.builds(lambda side, sp: ir.MacroAction("follow_wall", (("side", side),), sp),
              st.sampled_from(["left", "right"]), st.one_of(st.none(), st.just(ir.Var("measurement_value")))),
    st.builds(lambda sp: ir.MacroAction("follow_maze", (), sp), st.one_of(st.none(), st.just(ir.Var("measurement_value")))),
    # "wait 5 seconds or until C": a wait on the timer and C together (conditions are defined below)
    st.deferred(lambda: st.builds(lambda c, s: ir.WaitWhile(ir.negate(c), within=s), conditions, amounts)),
)

def _leading(statement):
    """The action a statement's English starts with or may start with: a choice or loop can be
    written with its condition after its first action ("avoid the wall if the car can turn left")."""
    if isinstance(statement, ir.If):
        return _leading(statement.branches[0].body[0])
    if isinstance(statement, ir.Loop):
        return _leading(statement.body[0])
    return statement


def _sayable(sequence: tuple) -> bool:
    """Whether actions written in one sentence read back: `avoid` right after a drive with no end is
    refused there ("move forward, avoid the wall" would turn at once: docs/language.md)."""
    return not any(isinstance(a, (ir.Move, ir.Veer)) and a.seconds is None and getattr(a, "inches", None) is None
                   and isinstance(b, ir.MacroAction) and b.name == "avoid"
                   for a, b in zip(sequence, map(_leading, sequence[1:]), strict=False))


def action_lists(least: int, most: int):
    return st.lists(actions, min_size=least, max_size=most).map(tuple).filter(_sayable)


simple_conditions = st.one_of(
    st.builds(lambda v, op, n: ir.Compare(ir.Var(v), op, ir.Number(n, "in")), distances,
              st.sampled_from(list(ir.NEGATED)), amounts),
    st.builds(lambda v, op, w: ir.Compare(ir.Var(v), op, ir.Var(w)), distances,
              st.sampled_from(["less", "greater"]), distances),
    st.builds(ir.BallSeen, st.booleans()),
    st.builds(lambda d, neg: ir.MacroCondition("can_turn", (("direction", d),), neg),
              st.sampled_from(["left", "right"]), st.booleans()),
    st.builds(lambda d, neg: ir.MacroCondition("hit", (("direction", d),), neg),
              st.sampled_from(["forward", "backward"]), st.booleans()),
    st.builds(lambda d, neg: ir.MacroCondition("exists", (("direction", d),), neg),
              st.sampled_from(["forward", "backward", "left", "right"]), st.booleans()),
)


# `and` binds tighter than `or`; English has no brackets, so an `or` is never inside an `and`
conjunctions = st.lists(simple_conditions, min_size=2, max_size=3).map(lambda t: ir.AllOf(tuple(t)))
conditions = st.one_of(
    simple_conditions, simple_conditions, conjunctions,
    st.lists(st.one_of(simple_conditions, conjunctions), min_size=2, max_size=3).map(lambda t: ir.AnyOf(tuple(t))),
)


def choice(branches) -> ir.If:
    """A choice as nlgraph reads it: an `otherwise` whose only statement is a choice is that
    choice's `otherwise if` ("otherwise, if C, A" reads as "otherwise if C, A")."""
    last = branches[-1]
    if last.condition is None and len(last.body) == 1 and isinstance(last.body[0], ir.If):
        branches = list(branches[:-1]) + list(last.body[0].branches)
    return ir.If(tuple(branches))


def _if(body):
    def make(conds, bodies, has_else, else_body):
        branches = [ir.Branch(c, b) for c, b in zip(conds, bodies, strict=True)]
        if has_else:
            branches.append(ir.Branch(None, else_body))
        return choice(branches)
    return st.integers(1, 3).flatmap(lambda k: st.builds(
        make, st.lists(conditions, min_size=k, max_size=k), st.lists(body, min_size=k, max_size=k),
        st.booleans(), body))


def bodies(depth):
    """Actions, optionally ending with one nested conditional (nesting is tail-only in English)."""
    flat = action_lists(1, 3)
    if depth == 0:
        return flat
    inner = bodies(depth - 1)
    nested = st.one_of(st.builds(lambda c, b: ir.Loop(c, b), conditions, inner.filter(loopable)), _last_only(inner))
    return st.one_of(flat, st.builds(lambda a, n: tuple(a) + (n,), action_lists(0, 2), nested).filter(_sayable))


def _last_only(inner):
    """A choice whose branches are plain actions except the last, which may nest further: written
    in one sentence, an inner `otherwise` would belong to the innermost `if`, so only the last
    branch can hold a nested conditional."""
    flat = action_lists(1, 2)

    def make(conds, flats, last, has_else):
        branches = [ir.Branch(c, b) for c, b in zip(conds[:-1], flats, strict=False)]  # flats has one more
        if has_else:
            branches.append(ir.Branch(conds[-1], flats[-1] if flats else last))
            branches.append(ir.Branch(None, last))
        else:
            branches.append(ir.Branch(conds[-1], last))
        return choice(branches)
    return st.integers(1, 3).flatmap(lambda k: st.builds(
        make, st.lists(conditions, min_size=k, max_size=k), st.lists(flat, min_size=k, max_size=k), inner, st.booleans()))


def timeable(body) -> bool:
    """A body `for N seconds, …` repeats: not one turn with no angle (nor one `turn around`), which is
    that turn for N seconds."""
    return not (len(body) == 1 and isinstance(body[0], ir.Turn) and body[0].seconds is None and not body[0].continuous
                and (body[0].degrees is None or body[0].direction == "around"))


def loopable(body) -> bool:
    """A body a loop writes as its own: not one `turn around` (half turns until C, or a spin? E208),
    nor one turn with no angle (`until C, turn left` turns on until C, as `turn left until C` does)."""
    return not (len(body) == 1 and isinstance(body[0], ir.Turn) and (body[0].direction == "around" or (
        body[0].degrees is None and body[0].seconds is None)))


def countable(body) -> bool:
    """A body a count can repeat: not only motions with no end (`move forward twice` is E203)."""
    return not all(ir.goes_on(statement) for statement in body)


statements = st.one_of(
    actions,
    st.builds(lambda n, b: ir.Repeat(n, b), st.integers(2, 5), action_lists(1, 3).filter(countable)),
    st.builds(lambda n, b: ir.Timed(n, b), amounts, action_lists(1, 3).filter(timeable)),
    _if(action_lists(1, 3)),
    st.builds(lambda c, b: ir.Loop(c, b), conditions, bodies(2).filter(loopable)),
    _last_only(bodies(1)),
    st.builds(ir.WaitWhile, conditions.filter(lambda c: not any(isinstance(t, ir.MacroCondition) for t in ir.leaves(c))
                                              and writable(ir.negate(c)))),
)
programs = st.lists(statements, min_size=1, max_size=6)

NAMES = ["patrol", "zigzag", "sweep the room", "square dance"]


@st.composite
def programs_with_phrases(draw):
    """Phrases defined first, then used (as actions, repeated, or in a branch)."""
    names = draw(st.lists(st.sampled_from(NAMES), min_size=1, max_size=2, unique=True))
    defines = [ir.Define(n, draw(action_lists(1, 3))) for n in names]
    uses = st.sampled_from(names).map(ir.UsePhrase)
    rest = draw(st.lists(st.one_of(actions, uses, st.builds(lambda u, n: ir.Repeat(n, (u,)), uses, st.integers(2, 4))),
                         min_size=1, max_size=4))
    return defines + rest


@st.composite
def nested(draw, depth=3):
    """Bodies of any length at any depth: only indented blocks can write these."""
    if depth == 0:
        return draw(action_lists(1, 2))
    items = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["action", "if", "loop", "repeat", "timed"]))
        if kind == "action":
            items.append(draw(actions))
        elif kind == "if":
            branches = [ir.Branch(draw(conditions), draw(nested(depth - 1)))]
            if draw(st.booleans()):
                branches.append(ir.Branch(draw(conditions), draw(nested(depth - 1))))
            if draw(st.booleans()):
                branches.append(ir.Branch(None, draw(nested(depth - 1))))
            items.append(choice(branches))
        elif kind == "loop":
            items.append(ir.Loop(draw(conditions), draw(nested(depth - 1).filter(loopable))))
        elif kind == "repeat":
            items.append(ir.Repeat(draw(st.integers(2, 4)), draw(nested(depth - 1).filter(countable))))
        else:
            items.append(ir.Timed(draw(amounts), draw(nested(depth - 1).filter(timeable))))
    return tuple(items)


def strip(node):
    """The IR without spans and macro tags, for comparison."""
    if isinstance(node, (tuple, list)):
        return tuple(strip(n) for n in node)
    if dataclasses.is_dataclass(node):
        return (type(node).__name__,) + tuple(strip(getattr(node, f.name)) for f in dataclasses.fields(node)
                                               if f.name not in ("span", "macro"))
    return node


def _round_trip(program, rng, blocks: bool = False) -> None:
    """The program written as English with random synonyms reads back as the same program."""
    text = to_english(program, LEXICON, choose=rng.choice, blocks=blocks)
    statements, diagnostics, _ = front_end(Source("m.txt", text), LEXICON)
    assert not [d for d in diagnostics if d.severity == "error"], (text, diagnostics)
    assert strip(statements) == strip(program), text


@settings(max_examples=400, deadline=None)
@given(programs, st.randoms(use_true_random=False))
def test_ir_to_english_and_back(program, rng):
    _round_trip(program, rng)


@settings(max_examples=150, deadline=None)
@given(programs_with_phrases(), st.randoms(use_true_random=False))
def test_phrases_round_trip(program, rng):
    _round_trip(program, rng)


@settings(max_examples=150, deadline=None)
@given(nested(), st.randoms(use_true_random=False))
def test_indented_blocks_round_trip(program, rng):
    _round_trip(program, rng, blocks=True)


@settings(max_examples=200, deadline=None)
@given(programs)
def test_generated_programs_pass_the_structural_checks(program):
    result = compile_mission(to_english(program, LEXICON))
    assert result.ok, [d.message for d in result.diagnostics]
    structural = [d for d in verify_instructions(result.instructions) if d.code.startswith("V1")]
    assert structural == [], (to_english(program, LEXICON), structural)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from([ir.MacroAction("follow_maze", ()), ir.MacroAction("follow_wall", (("side", "right"),))]),
       conditions, amounts, st.randoms(use_true_random=False))
def test_a_follow_bounded_by_a_time_or_a_condition_is_written_as_one(follow, condition, seconds, rng):
    """A follow's loop `within` a time has one English form, `follow … for N seconds or until C`,
    which reads back as that loop and the stop that ends it."""
    loop = ir.Loop(ir.negate(condition), (follow,), within=seconds)
    text = to_english([loop], LEXICON, choose=rng.choice)
    statements, diagnostics, _ = front_end(Source("m.txt", text), LEXICON)
    assert not [d for d in diagnostics if d.severity == "error"], (text, diagnostics)
    assert strip(statements) == strip([loop, ir.Stop()]), text
