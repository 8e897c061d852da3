"""Edges no path takes, found with z3 (nlgraph/verify/branches.py): the dead branch and the
always-true test, each with the tests that rule it out; checked against the runtime's own
comparisons on every reading; and what `prove` does without z3."""

import json
import shutil
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nlgraph.cli import main
from nlgraph.compiler import compile_mission
from nlgraph.conditions import evaluate
from nlgraph.sim.broker import compare

from conftest import ROOT

z3 = pytest.importorskip("z3", reason="z3 is not installed (pip install 'nlgraph[prove]')")
from nlgraph.verify.branches import DRIVE_PER_TICK, branches  # noqa: E402

HAVE_SPIN = shutil.which("spin") is not None and (shutil.which("gcc") or shutil.which("cc")) is not None
needs_spin = pytest.mark.skipif(not HAVE_SPIN, reason="SPIN and gcc are not installed (apt-get install spin gcc)")
DEAD = ("pan the camera left\nget the left distance\nif the left distance is greater than 30 inches, stop\n"
        "otherwise, if the left distance is greater than 40 inches, turn left\n")
ALWAYS = ("while the forward distance is greater than 30 inches:\n    move forward\n"
          "    if the forward distance is greater than 20 inches, get the forward distance\nstop\n")


def instructions(text):
    compiled = compile_mission(text)
    assert compiled.ok, compiled.diagnostics
    return compiled.instructions


def test_a_dead_branch_comes_with_the_tests_that_rule_it_out():
    """`otherwise, if …` is the choice's `otherwise if` (check_alt I4), as the thesis writes it."""
    found = branches(instructions(DEAD))
    assert found.complete
    assert [(e.test, e.edge, e.reasons) for e in found.never] == [
        (4, "true", ("I2 (line 3) requires left <= 30", "I4 (line 4) requires left > 40"))]


def test_a_test_inside_a_loop_that_already_decides_it_is_always_true():
    found = branches(instructions(ALWAYS))
    assert [(e.test, e.edge, e.reasons) for e in found.never] == [
        (2, "false", ("I0 (line 1) requires front > 30", "I2 (line 3) requires front <= 20"))]


def test_readings_change_while_the_rover_moves_so_a_later_test_is_open_again():
    """After a turn (a wait while moving) the front may read anything: the same test decides
    nothing any more."""
    found = branches(instructions("if the forward distance is greater than 30 inches:\n    turn the car left\n"
                                  "    if the forward distance is less than 20 inches, stop\n"))
    assert found.never == ()


def test_the_sensors_range_is_a_reason_too():
    found = branches(instructions("move forward\nif the forward distance is less than 200 inches, stop\n"))
    assert [(e.edge, e.reasons) for e in found.never] == [
        ("false", ("I1 (line 2) requires front >= 200", "the sensors read 1–160 in"))]


def test_driving_the_front_nears_by_a_bounded_step_a_tick_in_the_static_world_only():
    """A pan head already facing left answers at the next tick: in that tick the rover, driving,
    comes at most DRIVE_PER_TICK nearer, so a front over 30 in is still over 20 in — in the static
    world. In the free world any reading may follow; stored values stay in both."""
    text = ("pan the camera left\nwhile the forward distance is greater than 30 inches:\n    move forward\n"
            "    pan the camera left\n    if the forward distance is greater than 20 inches, get the forward distance\n"
            "stop\n")
    static = branches(instructions(text))
    assert [(e.test, e.edge) for e in static.never] == [(4, "false")]
    assert any("nears by at most 1.44 in a tick" in reason for reason in static.never[0].reasons)
    assert branches(instructions(text), "free").never == ()
    assert [e.test for e in branches(instructions(DEAD), "free").never] == [4]


def test_a_bound_per_tick_ahead_matches_the_simulated_sonar():
    from nlgraph.sim.loop import DT, PING_EVERY
    from nlgraph.sim.physics import RoverSpec
    assert DRIVE_PER_TICK == pytest.approx(RoverSpec().top_speed * PING_EVERY * DT)


@pytest.mark.parametrize("mission", ["table_6_5_maze1_path1", "table_6_6_maze1_path2"])
def test_the_wall_follow_steps_stop_branch_is_dead_inside_a_loop_that_keeps_the_way_clear(mission):
    found = branches(instructions((ROOT / "corpus" / f"{mission}.txt").read_text(encoding="utf-8")))
    assert found.complete and len(found.never) == 2
    assert all(e.edge == "false" and "requires front > 30" in e.reasons[0] and "requires front <= 20" in e.reasons[-1]
               for e in found.never)


def test_every_corpus_mission_is_searched_to_the_end_within_the_default_budget():
    for path in sorted((ROOT / "corpus").glob("*.txt")):
        found = branches(instructions(path.read_text(encoding="utf-8")))
        assert found.complete, (path.name, found.note)


def test_a_budget_that_runs_out_claims_nothing():
    text = (ROOT / "corpus" / "table_6_7_maze1_path3.txt").read_text(encoding="utf-8")
    found = branches(instructions(text), time_limit=0.01)
    assert not found.complete and found.never == () and "time budget" in found.note


# ---- against the runtime: chains of tests on one stored reading, every reading tried
OPS = ("less", "greater", "less_equal", "greater_equal", "equal", "not_equal")
WORDS = {"less": "less than", "greater": "greater than", "less_equal": "at most", "greater_equal": "at least",
         "equal": "equal to", "not_equal": "not equal to"}


def _taken(program, value: float) -> set:
    """The edges the broker's own comparisons take with the left distance at `value` (the rover
    stands still, so one reading holds throughout)."""
    taken, pc = set(), 0
    while pc != -1:
        ins = program[pc]
        if ins["inst_type"] in ("check", "check_alt"):
            def read(c):
                return compare(value if c["param_1"] == "left_distance" else c["param_1"], c["equality"], c["param_2"])
            edge = evaluate(ins["parameters"], read)
            taken.add((pc, "true" if edge else "false"))
            pc = ins["inst_next"] if edge else ins["inst_fail_next"]
        else:
            pc = ins["inst_next"]
    return taken


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(OPS), st.integers(2, 15).map(lambda n: n * 10)), min_size=1, max_size=4),
       st.booleans())
def test_z3_finds_exactly_the_edges_no_reading_takes(tests, chained):
    """Sound and, for a rover standing still, complete: an edge is reported never taken exactly
    when no reading from 1 to 160 in (every quarter inch) makes the broker take it."""
    lines = ["pan the camera left", "get the left distance"]
    for k, (op, threshold) in enumerate(tests):
        lead = "otherwise, if" if chained and k else "if"
        lines.append(f"{lead} the left distance is {WORDS[op]} {threshold} inches, pan the camera left")
    program = instructions("\n".join(lines) + "\n")
    observed = set().union(*(_taken(program, v / 4) for v in range(4, 641)))
    reached = {pc for pc, _ in observed}
    expected = {(pc, edge) for pc in reached for edge in ("true", "false")} - observed
    found = branches(program)
    assert found.complete
    assert {(e.test, e.edge) for e in found.never} == expected


# ---- the command line
@needs_spin
def test_prove_explains_the_dead_branch_and_reports_the_always_true_test(tmp_path, capsys):
    dead, always = tmp_path / "dead.txt", tmp_path / "always.txt"
    dead.write_text(DEAD, encoding="utf-8")
    always.write_text(ALWAYS, encoding="utf-8")
    assert main(["prove", str(dead)]) == 0
    out = capsys.readouterr().out
    assert "dead.txt:4:60: warning[P120]: this never runs under the static world" in out
    assert ("note: why (z3, every path with each loop unrolled 3 passes): I2 (line 3) requires left <= 30; "
            "I4 (line 4) requires left > 40") in out
    assert "edges no path takes (z3, each loop unrolled 3 passes): 1" in out
    assert main(["prove", str(always), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)["branches"]
    assert report["complete"] and report["never_taken"] == [
        {"test": 2, "edge": "false", "reasons": ["I0 (line 1) requires front > 30", "I2 (line 3) requires front <= 20"]}]
    assert main(["prove", str(always)]) == 0
    assert "always.txt:3:5: warning[P121]: this test is always true here under the static world" in capsys.readouterr().out


def test_prove_rejects_a_bad_unroll(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n", encoding="utf-8")
    assert main(["prove", str(mission), "--unroll", "0"]) == 2
    assert "--unroll must be a whole number from 1 to 20" in capsys.readouterr().err


@needs_spin
def test_without_z3_prove_says_what_to_install_and_one_property_still_works(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "z3", None)  # `import z3` raises ImportError
    monkeypatch.delitem(sys.modules, "nlgraph.verify.branches", raising=False)
    mission = tmp_path / "m.txt"
    mission.write_text(DEAD, encoding="utf-8")
    assert main(["prove", str(mission)]) == 2
    assert "pip install 'nlgraph[prove]'" in capsys.readouterr().err
    assert main(["prove", str(mission), "--property", "safety"]) == 0
    assert main(["check", "--prove", str(mission)]) == 0
    captured = capsys.readouterr()
    assert "--prove skipped" in captured.err and "nlgraph[prove]" in captured.err


def test_a_source_that_is_not_an_object_is_read_as_none():
    """An instruction array edited by hand may give `source` any JSON value: the branch search and
    the Promela model read it as no source (the search raised AttributeError on a number)."""
    from nlgraph.verify.promela import to_promela

    compiled = compile_mission("if the camera sees the ball, if the camera does not see the ball, stop").instructions
    for odd in (3.5, True, "text", [1]):
        edited = [{**ins, "source": odd} for ins in compiled]
        assert [(e.test, e.edge) for e in branches(edited).never] == [(1, "true")]
        assert "I0:" in to_promela(edited)
