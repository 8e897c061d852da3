"""Model checking: the Promela translator's output (golden files), and each property with a
mission that breaks it and one that keeps it, checked by SPIN (skipped, saying why, without it)."""

import json
import os
import shutil
import subprocess

import pytest

from nlgraph.cli import main
from nlgraph.compiler import compile_mission
from nlgraph.verify.promela import PROPOSITIONS, levels_for, stopping_distance, to_promela

from conftest import ROOT

GOLDEN = ROOT / "tests" / "golden" / "promela"
HAVE_SPIN = shutil.which("spin") is not None and (shutil.which("gcc") or shutil.which("cc")) is not None
needs_spin = pytest.mark.skipif(not HAVE_SPIN, reason="SPIN and gcc are not installed (apt-get install spin gcc)")

MODELS = {  # golden file -> (mission, environment, property)
    "look_then_stop": ("move forward\nwhen the forward distance is less than 30 inches, stop", "static", "safety"),
    "blind_move": ("move forward 10 inches", "free", "safety"),
    "side_reading": ("if the forward distance is less than 30 inches, pan the camera left\nget the left distance",
                     "static", "pan"),
    "compare_stored": ("pan the camera right\nget the right distance\nset the measurement value to 30\n"
                       "if the right distance is greater than the measurement value, turn left", "static", "measured"),
    "many_kinds": ("for 5 seconds, move forward\nif the camera sees the orange ball and the forward distance is equal to "
                   "30 inches, move backward 5 inches\nset the speed of the car to 30\nif the speed is less than 40 or "
                   "the back distance is less than 10 inches, stop\nwait 2 seconds", "free", "safety"),
    "veer_then_look": ("veer left\nwhile the forward distance is greater than 20 inches, get the right distance\n"
                       "stop\npan the camera right", "static", "pan"),
    "ball_search": ("while the camera cannot see the orange ball, turn the car right 5 degrees", "static", "termination"),
}


def instructions(text):
    compiled = compile_mission(text)
    assert compiled.ok, compiled.diagnostics
    return compiled.instructions


@pytest.mark.parametrize("name", sorted(MODELS))
def test_promela_models_are_golden(name):
    text, environment, prop = MODELS[name]
    model = to_promela(instructions(text), environment, prop)
    path = GOLDEN / f"{name}.pml"
    if os.environ.get("NLGRAPH_UPDATE_SNAPSHOTS"):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(model, encoding="utf-8")
    assert path.exists(), f"missing golden model {path}; write it with NLGRAPH_UPDATE_SNAPSHOTS=1"
    assert model == path.read_text(encoding="utf-8")


def test_levels_cut_the_line_at_the_missions_thresholds():
    scales = levels_for(instructions("while the forward distance is greater than 30 inches, move forward\nstop"))
    ahead = scales.ahead
    assert 30.0 in ahead.thresholds and scales.safe in ahead.thresholds
    assert scales.safe == pytest.approx(stopping_distance(50)) == pytest.approx(5.0)
    assert ahead.of(29.0) < ahead.of(30.0) < ahead.of(31.0) and ahead.of(30.0) % 2 == 1 and ahead.of(31.0) % 2 == 0
    assert ahead.describe(ahead.of(31.0)).startswith("30–")


def test_a_faster_mission_needs_a_longer_stopping_distance():
    slow = levels_for(instructions("move forward"))
    fast = levels_for(instructions("set the speed of the car to 100\nmove forward"))
    assert fast.safe > slow.safe


@needs_spin
@pytest.mark.parametrize("prop, breaks, keeps", [
    ("safety", "move forward 10 inches",
     "move forward\nwhen the forward distance is less than 30 inches, stop"),
    ("pan", "if the forward distance is less than 30 inches, pan the camera left\nget the left distance",
     "pan the camera left\nget the left distance"),
    ("measured", "pan the camera left\nif the forward distance is less than 30 inches, get the left distance\n"
                 "if the left distance is less than 20 inches, stop",
     "pan the camera left\nget the left distance\nif the left distance is less than 20 inches, stop"),
])
def test_each_property_has_a_mission_that_breaks_it_and_one_that_keeps_it(prop, breaks, keeps):
    from nlgraph.verify.prove import check
    bad, good = check(instructions(breaks), prop), check(instructions(keeps), prop)
    assert (bad.status, good.status) == ("fails", "holds"), (bad, good)
    assert bad.trail and bad.states > 0 and good.states > 0


@needs_spin
@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_golden_model_is_checked_to_a_verdict(name):
    """SPIN reads each model and reaches holds or fails: no syntax it rejects, no budget run out."""
    from nlgraph.verify.prove import check
    text, environment, prop = MODELS[name]
    assert check(instructions(text), prop, environment).status in ("holds", "fails")


@needs_spin
def test_path_sensitive_where_the_data_flow_warning_is_not():
    """V204 looks at every path at once: the pan head faces left on one path, so it says nothing;
    the model checker finds the path where it still faces ahead."""
    text = MODELS["side_reading"][0]
    assert not [d for d in compile_mission(text).diagnostics if d.code == "V204"]
    from nlgraph.verify.prove import check
    result = check(instructions(text), "pan")
    assert result.status == "fails" and result.at == 2  # the GET


@needs_spin
def test_the_free_world_breaks_what_the_static_world_keeps():
    from nlgraph.verify.prove import check
    program = instructions(MODELS["look_then_stop"][0])
    assert check(program, "safety", "static").status == "holds"
    free = check(program, "safety", "free")
    assert free.status == "fails" and free.environment == "free"


@needs_spin
def test_the_shortest_counterexample_is_a_table_of_ticks(capsys, tmp_path):
    mission = tmp_path / "blind.txt"
    mission.write_text("turn left\nmove forward 20 inches\n", encoding="utf-8")
    assert main(["prove", str(mission), "--property", "safety"]) == 1
    out = capsys.readouterr().out
    assert "blind.txt:2:1: error[P101]" in out and "under the static world" in out
    assert "tick 1: ran 0 `turn left`" in out and "`move forward 20 inches`" in out
    assert "safety: fails under the static world" in out


@needs_spin
def test_prove_json_lists_every_property(tmp_path, capsys):
    mission = tmp_path / "ok.txt"
    mission.write_text(MODELS["look_then_stop"][0] + "\n", encoding="utf-8")
    assert main(["prove", str(mission), "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [r["property"] for r in data["results"]] == ["safety", "pan", "measured", "termination"]
    assert all(r["status"] == "holds" and r["states"] > 0 for r in data["results"]) and data["environment"] == "static"


@needs_spin
@pytest.mark.parametrize("formula, wanted", [("[] (driving -> !front_close)", 0), ("<> ended", 1)])
def test_user_ltl_properties(formula, wanted, tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text(MODELS["look_then_stop"][0] + "\n", encoding="utf-8")
    # the second never ends when the world keeps the front far: the static world lets it
    assert main(["prove", str(mission), "--property", "safety", "--ltl", formula]) == wanted
    assert ("ltl: holds" if wanted == 0 else "ltl: fails") in capsys.readouterr().out


@needs_spin
def test_the_thesis_maze_mission_proves_safe():
    from nlgraph.verify.prove import prove
    program = instructions((ROOT / "corpus" / "table_6_7_maze1_path3.txt").read_text(encoding="utf-8"))
    # (about 30 s of SPIN alone; the budget is wide so a loaded machine gives the verdict, not a timeout)
    assert [r.status for r in prove(program, ("safety",), time_limit=600.0)] == ["holds"]


@needs_spin
def test_exported_models_are_promela_spin_accepts(tmp_path):
    mission = tmp_path / "m.txt"
    mission.write_text(MODELS["side_reading"][0] + "\n", encoding="utf-8")
    out = tmp_path / "m.pml"
    assert main(["export", "--promela", str(mission), "-o", str(out), "--property", "pan"]) == 0
    done = subprocess.run(["spin", "-a", "m.pml"], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0 and (tmp_path / "pan.c").exists(), done.stdout + done.stderr


def test_without_spin_prove_says_what_to_install(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n", encoding="utf-8")
    assert main(["prove", str(mission)]) == 2
    assert "apt-get install spin gcc" in capsys.readouterr().err


@pytest.mark.parametrize("formula", ["[] (flying)", "<> ended; system(1)"])
def test_ltl_formulas_name_only_known_propositions(formula, tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n", encoding="utf-8")
    assert main(["prove", str(mission), "--ltl", formula]) == 2
    err = capsys.readouterr().err
    assert "--ltl" in err and ("driving" in err or "only propositions" in err)
    assert set(PROPOSITIONS) >= {"driving", "front_close", "ended"}


@needs_spin
def test_a_branch_an_earlier_test_already_decides_is_dead(tmp_path, capsys):
    mission = tmp_path / "dead.txt"
    mission.write_text("pan the camera left\nget the left distance\nif the left distance is greater than 30 inches, stop\n"
                       "otherwise, if the left distance is greater than 40 inches, turn left\n", encoding="utf-8")
    assert main(["prove", str(mission)]) == 0  # a dead branch is a warning
    out = capsys.readouterr().out
    assert "dead.txt:4:60: warning[P120]: this never runs under the static world" in out
    assert "dead branches: 1" in out


@needs_spin
def test_a_loop_whose_test_stays_true_never_ends():
    from nlgraph.verify.prove import dead_branches
    program = instructions("pan the camera left\nwhile the left distance is less than 200 inches, get the left distance\n"
                           "stop")
    dead, search = dead_branches(program)
    assert search.status == "holds" and [(d.test, d.loop_never_ends) for d in dead] == [(1, True)]
    assert dead_branches(instructions(MODELS["look_then_stop"][0]))[0] == []


@needs_spin
def test_check_prove_adds_the_proofs_to_the_check(tmp_path, capsys):
    mission = tmp_path / "blind.txt"
    mission.write_text("move forward 10 inches\n", encoding="utf-8")
    assert main(["check", str(mission)]) == 0
    assert main(["check", "--prove", str(mission)]) == 1
    assert "error[P101]" in capsys.readouterr().out


def test_check_prove_without_spin_notes_it_and_keeps_the_check(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n", encoding="utf-8")
    assert main(["check", "--prove", str(mission)]) == 0
    captured = capsys.readouterr()
    assert "--prove skipped" in captured.err and "m.txt: ok" in captured.out


@needs_spin
def test_a_test_the_model_cannot_express_is_inconclusive_not_a_wrong_proof(tmp_path, capsys):
    mission = tmp_path / "speed.txt"
    mission.write_text("set the measurement value to 40\nif the speed is less than the measurement value, stop\n",
                       encoding="utf-8")
    assert main(["prove", str(mission)]) == 0
    out = capsys.readouterr().out
    assert "warning[P100]" in out and "cannot model the test `speed < measurement_value`" in out
    assert "holds" not in out
    assert main(["export", "--promela", str(mission)]) == 1


@needs_spin
@pytest.mark.parametrize("mission", ["table_6_3_complex2", "table_6_9_maze2_path2", "section_6_2_collision"])
def test_corpus_counterexamples_replay_to_the_runtimes_safety_stop(mission):
    """The proof and the runtime agree: the real nodes, fed the counterexample's readings, stop
    the rover with the broker's safety stop."""
    from nlgraph.verify.prove import check
    from nlgraph.verify.replay import replay
    program = instructions((ROOT / "corpus" / f"{mission}.txt").read_text(encoding="utf-8"))
    result = check(program, "safety")
    replayed = replay(program, result)
    assert result.status == "fails" and replayed.agrees, replayed.summary
    assert "safety stop" in replayed.summary


@needs_spin
def test_prove_replay_shows_the_runtime_meeting_the_same_fault(tmp_path, capsys):
    mission = tmp_path / "side.txt"
    mission.write_text(MODELS["side_reading"][0] + "\n", encoding="utf-8")
    assert main(["prove", str(mission), "--property", "pan", "--replay", "--format", "json"]) == 1
    result = json.loads(capsys.readouterr().out)["results"][0]
    assert result["status"] == "fails" and result["replay"]["agrees"]
    assert "pan head faced 0°" in result["replay"]["summary"] and result["replay"]["instruction"] == 2


def test_a_proof_that_holds_has_nothing_to_replay():
    from nlgraph.verify.prove import Result
    from nlgraph.verify.replay import reading, replay
    assert not replay([], Result("safety", "static", "holds")).agrees
    assert reading("20–28 in") == pytest.approx(27.75) and reading("160 in") == 160.0 and reading("30–inf in") < 160


@needs_spin
def test_a_wait_nothing_can_end_is_found_exactly():
    """The sensors never read more than 160 in, so this wait, whatever the data flow guesses,
    never ends in any run; one that a forward motion can end is not reported."""
    from nlgraph.verify.prove import dead_branches
    never = instructions("pan the camera left\nget the left distance\n"
                         "when the forward distance is greater than 300 inches, stop")
    dead, _ = dead_branches(never)
    assert [(d.test, d.loop_never_ends) for d in dead] == [(2, True)]
    ends = instructions("move forward\nwhen the forward distance is less than 30 inches, stop")
    assert dead_branches(ends)[0] == []


# ---- termination under stated fairness (P104)
@needs_spin
def test_a_search_for_the_ball_ends_under_a_fair_camera_and_only_under_it():
    from nlgraph.verify.prove import check
    program = instructions("while the camera cannot see the orange ball, turn the car right 5 degrees")
    assert check(program, "termination").status == "holds"
    # without the assumption a camera may hide the ball for ever: the same search need not end
    assert check(program, "ltl", ltl="<> ended").status == "fails"


@needs_spin
def test_a_drive_ends_in_a_bounded_world():
    from nlgraph.verify.prove import check
    assert check(instructions(MODELS["look_then_stop"][0]), "termination").status == "holds"


@needs_spin
def test_a_rover_waiting_still_for_a_reading_never_ends(tmp_path, capsys):
    mission = tmp_path / "wait.txt"
    mission.write_text("pan the camera left\nget the left distance\n"
                       "while the left distance is less than 40 inches, get the left distance\nstop\n", encoding="utf-8")
    assert main(["prove", str(mission), "--property", "termination"]) == 1
    out = capsys.readouterr().out
    assert "wait.txt:3:1: error[P104]: a run can go round here for ever" in out
    assert "termination: fails under the static world" in out


@needs_spin
def test_a_wall_follow_blocked_ahead_waits_for_ever():
    """Table 6.5's second loop holds the right wall while the right distance is under 50 in; blocked
    ahead, its step stops the rover, and a stopped rover's reading never changes: the loop never
    ends (in the simulator: the timeouts of table 6.6 in narrow corridors)."""
    from nlgraph.verify.prove import check
    result = check(instructions((ROOT / "corpus" / "table_6_5_maze1_path1.txt").read_text(encoding="utf-8")),
                   "termination")
    assert result.status == "fails" and result.detail.startswith("cycle")


# ---- replaying every kind of counterexample on the runtime
@needs_spin
def test_a_termination_counterexample_replays_as_the_runtime_going_round(tmp_path, capsys):
    mission = tmp_path / "wait.txt"
    mission.write_text("pan the camera left\nget the left distance\n"
                       "while the left distance is less than 40 inches, get the left distance\nstop\n", encoding="utf-8")
    assert main(["prove", str(mission), "--property", "termination", "--replay", "--format", "json"]) == 1
    result = json.loads(capsys.readouterr().out)["results"][0]
    assert result["replay"]["agrees"] and result["replay"]["instruction"] == 2
    assert "went round the counterexample's cycle (instructions 2, 3) 3 times" in result["replay"]["summary"]


@needs_spin
def test_a_termination_counterexample_the_safety_stop_ends_replays_as_that_stop():
    """Table 6.3's loop watches the left only; driving on, only the broker's safety stop ends it."""
    from nlgraph.verify.prove import check
    from nlgraph.verify.replay import replay
    program = instructions((ROOT / "corpus" / "table_6_3_complex2.txt").read_text(encoding="utf-8"))
    replayed = replay(program, check(program, "termination"))
    assert replayed.agrees and "safety stop" in replayed.summary and "did not end by itself" in replayed.summary


@needs_spin
def test_a_measured_counterexample_replays_as_the_broker_reading_an_unmeasured_value(tmp_path, capsys):
    mission = tmp_path / "unmeasured.txt"
    mission.write_text("pan the camera right\nif the camera sees the ball, get the right distance\n"
                       "if the right distance is greater than 30 inches, stop\n", encoding="utf-8")
    assert main(["prove", str(mission), "--property", "measured", "--replay"]) == 1
    out = capsys.readouterr().out
    assert ("replayed on the runtime nodes with these readings: the runtime's broker tested the right distance at "
            "instruction 3 before anything measured it (it read 0 in) — the same fault") in out


@needs_spin
def test_ltl_counterexamples_replay_as_the_same_run_or_say_why_not():
    """`[] !stopped` fails at the start, and the runtime starts the same way; `<> ended` fails in
    the model only because a node may never answer, and the runtime's nodes do answer."""
    from nlgraph.verify.prove import check
    from nlgraph.verify.replay import replay
    program = instructions(MODELS["look_then_stop"][0])
    same = replay(program, check(program, "ltl", ltl="[] !stopped"))
    assert same.agrees and "starting the same instructions in each" in same.summary
    other = replay(program, check(program, "ltl", ltl="<> ended"))
    assert not other.agrees and "ran the program to its end" in other.summary


@needs_spin
def test_the_camera_may_see_the_ball_from_the_start(tmp_path, capsys):
    """A first test of the camera can go either way: it is not a dead branch (the model once
    started with the ball unseen)."""
    mission = tmp_path / "ball.txt"
    mission.write_text("if the camera sees the orange ball, stop\notherwise, turn left\n", encoding="utf-8")
    assert main(["prove", str(mission)]) == 0
    out = capsys.readouterr().out
    assert "P120" not in out and "dead branches: 0" in out
