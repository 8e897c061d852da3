"""Every hostile input of the robustness issue gets a located error or a stated, bounded behaviour,
never a traceback: one regression test per signature (docs/limits.md)."""

import json

import pytest

from nlgraph.cli import main
from nlgraph.compiler import compile_mission


def _run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    assert "Traceback" not in out.out + out.err
    return code, out.out, out.err


def test_deep_also_chains_are_refused_with_a_limit():
    result = compile_mission("if the car hits the wall, stop. also " * 495 + "stop.")
    assert [d.code for d in result.diagnostics if d.severity == "error"] == ["E215"]


def test_deep_while_chains_are_refused_with_a_limit():
    result = compile_mission("while the camera can not see the ball, " * 300 + "stop.")
    assert any(d.code in ("E207", "E215") for d in result.diagnostics)


def test_a_huge_number_is_refused_not_infinity():
    result = compile_mission("move forward for " + "9" * 400 + " seconds")
    assert [d.code for d in result.diagnostics] == ["E302"]


@pytest.mark.parametrize("text,word", [
    ("[" * 1000, "nested too deeply"),
    ('[{"tier": 0, "inst_count": ' + "9" * 5000 + "}]", "cannot be read"),
])
def test_unreadable_instruction_json(tmp_path, capsys, text, word):
    path = tmp_path / "i.json"
    path.write_text(text)
    code, out, _ = _run(capsys, ["check", "--instructions", str(path)])
    assert code == 1 and word in out


def test_instruction_sources_out_of_range_do_not_break_rendering(tmp_path, capsys):
    bad = [{"tier": 0, "inst_type": "stop", "inst_count": 0, "inst_next": -1, "inst_fail_next": -1,
            "parameters": {"count": 0}, "source": {"line": -5, "column": 1_000_000_000}}]
    path = tmp_path / "i.json"
    path.write_text(json.dumps(bad))
    code, out, _ = _run(capsys, ["check", "--instructions", str(path)])
    assert code == 1 and len(out) < 2000


def test_a_forever_chain_is_checked_in_linear_time(tmp_path, capsys):
    chain = [{"tier": 0, "inst_type": "get", "inst_count": i, "inst_next": i + 1, "inst_fail_next": i + 1,
              "parameters": {"count": 0, "node": "ultrasonic", "get_param": "left_distance"}} for i in range(5000)]
    chain.append({"tier": 0, "inst_type": "loop", "inst_count": 5000, "inst_next": 5001, "inst_fail_next": 5000,
                  "parameters": {"count": 0, "param_1": "forward_distance", "param_2": 30.0, "equality": "less",
                                 "forever": True}})
    chain.append({"tier": 1, "inst_type": "run", "inst_count": 5001, "inst_next": 5000, "inst_fail_next": 5000,
                  "movement": {"direction": "stop"}, "parameters": {"count": 1, "movement": {"status": "active",
                                                                                           "achieved": False}}})
    path = tmp_path / "i.json"
    path.write_text(json.dumps(chain))
    code, out, _ = _run(capsys, ["check", "--instructions", str(path)])
    assert code == 1 and "V109" in out  # the loop's false edge returns to itself


@pytest.mark.parametrize("world,words", [
    ("walls:\n  - [0, 0, 1" + "0" * 400 + ", 0]\nstart: {x: 0, y: 5}\n", "finite numbers"),
    ("walls:\n  - [0, 0, !!float abc, 0]\nstart: {x: 0, y: 5}\n", "cannot be read"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 5}\nwhen: !!timestamp abc\n", "cannot be read"),
    ("[" * 5000, "nested more than"),
    ("a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n", "aliases"),
    ("walls:\n  - [0, 0, .nan, 0]\nstart: {x: 0, y: 5}\n", "finite numbers"),
    ("walls:\n  - [0, 0, 0, 0]\nstart: {x: 5, y: 5}\n", "no length"),
    ("walls:\n  - [0, 0, 100, 0]\nstart: {x: 50, y: 1}\n", "against the wall"),
])
def test_hostile_world_files(tmp_path, capsys, world, words):
    (tmp_path / "w.yaml").write_text(world)
    (tmp_path / "m.txt").write_text("stop\n")
    code, _, err = _run(capsys, ["run", str(tmp_path / "m.txt"), "--world", str(tmp_path / "w.yaml")])
    assert code == 1 and words in err and len(err) < 2000


def test_a_mission_cannot_name_a_world_outside_its_folder(tmp_path, capsys):
    (tmp_path / "m.txt").write_text("# world: /etc/passwd\nstop\n")
    for command in ("run", "check"):  # an error in the mission, at its line (E011), before anything runs
        code, out, err = _run(capsys, [command, str(tmp_path / "m.txt")])  # (check reports on stdout)
        said = out + err
        assert code == 1 and "m.txt:1:10: error[E011]" in said and "mission's own folder" in said and "root:" not in said


def test_a_world_line_too_long_for_a_file_name_is_an_error_at_the_line(tmp_path, capsys):
    """Looking for the file beside the mission raised OSError (name too long): an internal error."""
    (tmp_path / "m.txt").write_text("# world: " + "a" * 5000 + "\nstop\n")
    for command in ("check", "run"):
        code, out, err = _run(capsys, [command, str(tmp_path / "m.txt")])
        said = out + err
        assert code == 1 and "m.txt:1:10: error[E011]" in said and "internal error" not in said and len(said) < 4000


def test_a_lexicon_that_is_not_one_is_not_quoted(tmp_path, capsys):
    secret = tmp_path / "secret.txt"
    secret.write_text("password: hunter2\n")
    (tmp_path / "m.txt").write_text("stop\n")
    code, out, _ = _run(capsys, ["check", "--lexicon", str(secret), str(tmp_path / "m.txt")])
    assert code == 1 and "hunter2" not in out


@pytest.mark.parametrize("argv,words", [
    (["--seed", "-1"], "--seed"), (["--max-time", "nan"], "--max-time"), (["--max-time", "inf"], "--max-time"),
    (["--plot", "noext"], "PNG"), (["--plot", "out.jpg"], "PNG"),
])
def test_bad_run_flags_are_usage_errors(tmp_path, capsys, argv, words):
    (tmp_path / "m.txt").write_text("stop\n")
    code, _, err = _run(capsys, ["run", str(tmp_path / "m.txt"), *argv])
    assert code == 2 and words in err


def test_an_endless_input_is_refused_by_its_size(capsys):
    code, out, _ = _run(capsys, ["check", "/dev/zero"])
    assert code == 1 and "larger than" in out


def test_outputs_are_written_whole_and_only_what_was_asked(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("turn left\n")
    trace = tmp_path / "t.jsonl"
    trace.write_text("old\n")
    assert _run(capsys, ["run", str(mission), "--trace", str(trace), "--max-time", "0.01"])[0] == 3
    assert trace.read_text().startswith("{")  # replaced after the run, not truncated before it
    graph = tmp_path / "-x.dot"
    assert _run(capsys, ["graph", str(mission), "-o", str(graph)])[0] == 0
    assert graph.read_text().startswith("digraph") and not (tmp_path / "x.dot").exists()


def test_escape_sequences_are_printed_escaped(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("move \x1b[31mforward\n")
    code, out, _ = _run(capsys, ["check", str(mission)])
    assert code == 1 and "\x1b" not in out and "\\x1b" in out


@pytest.mark.parametrize("hidden, name", [("\u200b", "U+200B (zero width space)"), ("\u2060", "U+2060 (word joiner)"),
                                          ("\x07", "U+0007")])
def test_an_invisible_character_is_named_not_quoted_as_nothing(tmp_path, capsys, hidden, name):
    """Text pasted from a web page brings zero-width spaces: `unknown word ``` showed nothing."""
    mission = tmp_path / "m.txt"
    mission.write_text(f"move{hidden} forward for 2 seconds\n", encoding="utf-8")
    code, out, _ = _run(capsys, ["check", str(mission)])
    assert code == 1 and f"m.txt:1:5: error[E208]: an invisible character, {name}" in out


def test_ten_thousand_nested_checks_are_refused_quickly(tmp_path, capsys):
    import time

    nested = [{"tier": i, "inst_type": "check", "inst_count": i, "inst_next": i + 1, "inst_fail_next": -1,
               "parameters": {"count": 0, "param_1": "forward_distance", "param_2": 30.0, "equality": "less"}}
              for i in range(10_000)]
    nested.append({"tier": 10_000, "inst_type": "run", "inst_count": 10_000, "inst_next": -1, "inst_fail_next": -1,
                   "movement": {"direction": "stop"},
                   "parameters": {"count": 1, "movement": {"status": "active", "achieved": False}}})
    path = tmp_path / "deep.json"
    path.write_text(json.dumps(nested))
    started = time.process_time()
    code, out, _ = _run(capsys, ["check", "--instructions", str(path)])
    assert code == 1 and "tier" in out and "more problems" in out
    assert time.process_time() - started < 20  # was 92 s; refused by the stated tier limit (docs/limits.md)


def test_a_long_line_is_quoted_as_a_window(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("move forward " + "zorbly " * 20_000 + "\n")
    code, out, _ = _run(capsys, ["check", str(mission)])
    assert code == 1 and len(out) < 20_000 and "…" in out


@pytest.mark.parametrize("ending", ["\r\n", "\r"])
def test_windows_and_classic_mac_line_ends_end_lines(tmp_path, capsys, ending):
    # a lone \r was no line break: two lines read as one sentence, E201 at a `\x0d` column
    path = tmp_path / "m.txt"
    path.write_bytes(("\ufeffmove forward for 2 seconds" + ending + "turn purple" + ending).encode())
    code, out, _ = _run(capsys, ["check", str(path)])
    assert code == 1 and f"{path}:2:6: error[E208]: unknown word `purple`" in out
