"""Property tests: random programs as IR → English with random synonyms from the lexicon →
compile → the same IR. Every generated program also lowers to a graph that passes the
structural checks."""

import dataclasses

from hypothesis import given, settings, strategies as st

from nlgraph.compiler import compile_mission, front_end
from nlgraph.diagnostics import Source
from nlgraph.grammar.lexicon import load_lexicon
from nlgraph.ir import nodes as ir
from nlgraph.ir.english import to_english
from nlgraph.verify import verify_instructions

LEXICON = load_lexicon()
amounts = st.integers(1, 400).map(lambda n: n / 2)
distances = st.sampled_from(["left_distance", "right_distance", "forward_distance", "back_distance",
                             "measurement_value"])

actions = st.one_of(
    st.builds(ir.Move, st.sampled_from(["forward", "backward"])),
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
)

conditions = st.one_of(
    st.builds(lambda v, op, n: ir.Compare(ir.Var(v), op, ir.Number(n, "in")), distances,
              st.sampled_from(list(ir.NEGATED)), amounts),
    st.builds(lambda v, op, w: ir.Compare(ir.Var(v), op, ir.Var(w)), distances,
              st.sampled_from(["less", "greater"]), distances),
    st.builds(ir.BallSeen, st.booleans()),
    st.builds(lambda d, neg: ir.MacroCondition("can_turn", (("direction", d),), neg),
              st.sampled_from(["left", "right"]), st.booleans()),
    st.builds(lambda neg: ir.MacroCondition("hit", (), neg), st.booleans()),
    st.builds(lambda d, neg: ir.MacroCondition("exists", (("direction", d),), neg),
              st.sampled_from(["forward", "backward", "left", "right"]), st.booleans()),
)


def _if(body):
    def make(conds, bodies, has_else, else_body):
        branches = [ir.Branch(c, b) for c, b in zip(conds, bodies)]
        if has_else:
            branches.append(ir.Branch(None, else_body))
        return ir.If(tuple(branches))
    return st.integers(1, 3).flatmap(lambda k: st.builds(
        make, st.lists(conditions, min_size=k, max_size=k), st.lists(body, min_size=k, max_size=k),
        st.booleans(), body))


def bodies(depth):
    """Actions, optionally ending with one nested conditional (nesting is tail-only in English)."""
    flat = st.lists(actions, min_size=1, max_size=3).map(tuple)
    if depth == 0:
        return flat
    inner = bodies(depth - 1)
    nested = st.one_of(st.builds(lambda c, b: ir.Loop(c, b), conditions, inner), _last_only(inner))
    return st.one_of(flat, st.builds(lambda a, n: tuple(a) + (n,), st.lists(actions, max_size=2), nested))


def _last_only(inner):
    """A choice whose branches are plain actions except the last, which may nest further: written
    in one sentence, an inner `otherwise` would belong to the innermost `if`, so only the last
    branch can hold a nested conditional."""
    flat = st.lists(actions, min_size=1, max_size=2).map(tuple)

    def make(conds, flats, last, has_else):
        branches = [ir.Branch(c, b) for c, b in zip(conds[:-1], flats)]
        if has_else:
            branches.append(ir.Branch(conds[-1], flats[-1] if flats else last))
            branches.append(ir.Branch(None, last))
        else:
            branches.append(ir.Branch(conds[-1], last))
        return ir.If(tuple(branches))
    return st.integers(1, 3).flatmap(lambda k: st.builds(
        make, st.lists(conditions, min_size=k, max_size=k), st.lists(flat, min_size=k, max_size=k), inner, st.booleans()))


statements = st.one_of(
    actions,
    _if(st.lists(actions, min_size=1, max_size=3).map(tuple)),
    st.builds(lambda c, b: ir.Loop(c, b), conditions, bodies(2)),
    _last_only(bodies(1)),
    st.builds(ir.WaitWhile, conditions.filter(lambda c: not isinstance(c, ir.MacroCondition))),
)
programs = st.lists(statements, min_size=1, max_size=6)


def strip(node):
    """The IR without spans and macro tags, for comparison."""
    if isinstance(node, (tuple, list)):
        return tuple(strip(n) for n in node)
    if dataclasses.is_dataclass(node):
        return (type(node).__name__,) + tuple(strip(getattr(node, f.name)) for f in dataclasses.fields(node)
                                               if f.name not in ("span", "macro"))
    return node


@settings(max_examples=400, deadline=None)
@given(programs, st.randoms(use_true_random=False))
def test_ir_to_english_and_back(program, rng):
    text = to_english(program, LEXICON, choose=rng.choice)
    statements, diagnostics, _ = front_end(Source("m.txt", text), LEXICON)
    assert not [d for d in diagnostics if d.severity == "error"], (text, diagnostics)
    assert strip(statements) == strip(program), text


@settings(max_examples=200, deadline=None)
@given(programs)
def test_generated_programs_pass_the_structural_checks(program):
    result = compile_mission(to_english(program, LEXICON))
    assert result.ok, [d.message for d in result.diagnostics]
    structural = [d for d in verify_instructions(result.instructions) if d.code.startswith("V1")]
    assert structural == [], (to_english(program, LEXICON), structural)
