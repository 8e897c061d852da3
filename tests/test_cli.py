"""The command line as a user drives it: exit codes, JSON shapes, stdin, bad files."""

import json
import subprocess
import sys
import pytest

from nlgraph.cli import main
from nlgraph.compiler import compile_mission

from conftest import ROOT

MISSION = ROOT / "corpus" / "table_6_2_complex1.txt"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_check_clean_file(capsys):
    code, out, _ = run(capsys, "check", str(MISSION))
    assert code == 0 and out.strip().endswith("ok, 12 instructions")


def test_check_json_shape(capsys, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("turn left\notherwise, stop\n")
    code, out, _ = run(capsys, "check", str(MISSION), str(bad), "--format", "json")
    data = json.loads(out)
    assert code == 1
    first, second = data["files"]
    assert first["ok"] and first["instructions"] == 12 and first["diagnostics"] == []
    assert not second["ok"]
    assert second["diagnostics"][0] == {"code": "E210", "severity": "error", "message": "`otherwise` has no `if` before it",
                                        "line": 2, "column": 1, "end_line": 2, "end_column": 10,
                                        "help": "start the choice with `if …`, e.g. `if the car can turn left, turn the car left`"}


def test_check_reports_file_line_col(capsys, tmp_path):
    bad = tmp_path / "m.txt"
    bad.write_text("# world: open\nmove forward for -2 seconds\n")
    code, out, _ = run(capsys, "check", str(bad))
    assert code == 1 and f"{bad}:2:18: error[E301]" in out


def test_missing_file_is_a_usage_error(capsys, tmp_path):
    code, _, err = run(capsys, "check", str(tmp_path / "nope.txt"))
    assert code == 2 and "cannot read" in err


def test_binary_file_is_an_input_error(capsys, tmp_path):
    binary = tmp_path / "b.txt"
    binary.write_bytes(b"\x00\x01\x02\xff")
    code, out, _ = run(capsys, "check", str(binary))
    assert code == 1 and "E002" in out and "binary" in out


def test_not_utf8_is_an_input_error(capsys, tmp_path):
    latin = tmp_path / "l.txt"
    latin.write_bytes("turn left\nmove caf\xe9\n".encode("latin-1"))
    code, out, _ = run(capsys, "check", str(latin))
    assert code == 1 and "not UTF-8" in out and ":2:" in out


def test_compile_writes_json(capsys, tmp_path):
    out_file = tmp_path / "out.json"
    code, _, _ = run(capsys, "compile", str(MISSION), "-o", str(out_file))
    assert code == 0 and len(json.loads(out_file.read_text())) == 12
    # written in pieces, the file and standard output are the whole array, exactly as one dump
    code, out, _ = run(capsys, "compile", str(MISSION))
    instructions = compile_mission(MISSION.read_text(encoding="utf-8")).instructions
    assert out == out_file.read_text(encoding="utf-8") == json.dumps(instructions, indent=2) + "\n"


def test_compile_errors_go_to_stderr(capsys, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("set the speed to 150\n")
    code, out, err = run(capsys, "compile", str(bad))
    assert code == 1 and out == "" and "E302" in err


def test_stdin():
    result = subprocess.run([sys.executable, "-m", "nlgraph.cli", "compile", "-"], input="turn left\n",
                            capture_output=True, text=True)
    assert result.returncode == 0 and json.loads(result.stdout)[0]["movement"]["direction"] == "left"


def test_usage_error_exit_code():
    result = subprocess.run([sys.executable, "-m", "nlgraph.cli", "check"], capture_output=True, text=True)
    assert result.returncode == 2


def test_user_lexicon_adds_synonyms(capsys, tmp_path):
    words = tmp_path / "words.yaml"
    words.write_text("terms:\n  - {token: MOVE, values: [scoot], inflect: verb}\n")
    mission = tmp_path / "m.txt"
    mission.write_text("scoot forward for 2 seconds\n")
    code, out, _ = run(capsys, "check", str(mission), "--lexicon", str(words))
    assert code == 0 and "ok, 1 instruction" in out and "W10" not in out


def test_broken_user_lexicon_is_located(capsys, tmp_path):
    words = tmp_path / "words.yaml"
    words.write_text("terms:\n  - {token: ZOOM, values: [scoot]}\n")
    mission = tmp_path / "m.txt"
    mission.write_text("turn left\n")
    code, out, _ = run(capsys, "check", str(mission), "--lexicon", str(words))
    assert code == 1 and f"{words}:2:1: error[E001]: unknown token `ZOOM`" in out


def test_graph_dot(capsys, tmp_path):
    out_file = tmp_path / "g.dot"
    code, _, _ = run(capsys, "graph", str(ROOT / "corpus" / "table_4_1_avoid.txt"), "-o", str(out_file))
    dot = out_file.read_text()
    assert code == 0 and dot.startswith("digraph") and 'label="macro: avoid"' in dot
    assert "n5 -> n7 [style=dashed" in dot


def test_graph_unknown_format(capsys, tmp_path):
    code, _, err = run(capsys, "graph", str(MISSION), "-o", str(tmp_path / "g.jpg"))
    assert code == 2 and "unknown graph format" in err


@pytest.mark.skipif(__import__("shutil").which("dot") is None, reason="Graphviz is not installed")
def test_graph_svg(capsys, tmp_path):
    out_file = tmp_path / "g.svg"
    code, _, _ = run(capsys, "graph", str(MISSION), "-o", str(out_file))
    assert code == 0 and "<svg" in out_file.read_text()


def test_check_instructions_file(capsys, tmp_path):
    broken = tmp_path / "i.json"
    broken.write_text(json.dumps([{"tier": 0, "inst_type": "run", "inst_count": 0, "inst_next": 5,
                                   "inst_fail_next": 5, "movement": {"direction": "left"}, "parameters": {"count": 0}}]))
    code, out, _ = run(capsys, "check", "--instructions", str(broken))
    assert code == 1 and "V101" in out and "`inst_next` is 5" in out
    good = tmp_path / "g.json"
    run(capsys, "compile", str(MISSION), "-o", str(good))
    code, out, _ = run(capsys, "check", "--instructions", str(good))
    assert code == 0


def test_bad_json_instructions_file_is_located(capsys, tmp_path):
    broken = tmp_path / "i.json"
    broken.write_text('[\n  {"tier": 0,,}\n]')
    code, out, _ = run(capsys, "check", "--instructions", str(broken))
    assert code == 1 and ":2:" in out and "E003" in out


@pytest.mark.parametrize("text,words", [("terms: 5\n", "`terms` must be a list"),
                                        ("terms:\n  - {tokens: CAN, values: [x]}\n", "`tokens` must be a list"),
                                        ("terms:\n  - {token: MOVE, values: [no]}\n", "quote such words")])
def test_malformed_user_lexicons_are_reported(capsys, tmp_path, text, words):
    lexicon = tmp_path / "words.yaml"
    lexicon.write_text(text)
    mission = tmp_path / "m.txt"
    mission.write_text("turn left\n")
    code, out, _ = run(capsys, "check", str(mission), "--lexicon", str(lexicon))
    assert code == 1 and words in out and str(lexicon) in out


def test_node_refuses_without_a_middleware_or_a_mission(tmp_path):
    assert main(["node", "movement"]) == 2
    assert main(["node", "message_broker", "--ros2"]) == 2
    bad = tmp_path / "graph.json"
    bad.write_text('[{"inst_count": 0}]')
    assert main(["node", "message_broker", "--ros2", "--instructions", str(bad)]) == 2
    assert main(["node", "message_broker", "--ros2", "--instructions", str(tmp_path / "missing.json")]) == 2
    broken = tmp_path / "broken.txt"
    broken.write_text("move the car sideways\n")
    assert main(["node", "message_broker", "--ros2", "--mission", str(broken)]) == 2
    assert main(["node", "sim", "--ros2", "--rate", "9"]) == 2
    assert main(["node", "sim", "--ros2", "--seed", "-1"]) == 2
    assert main(["node", "sim", "--ros2", "--max-time", "-3"]) == 2


def test_node_sim_refuses_an_unknown_world_with_a_located_error(capsys):
    pytest.importorskip("rclpy")
    assert main(["node", "sim", "--ros2", "--world", "nowhere"]) == 1
    assert "error[E011]: no world named `nowhere`" in capsys.readouterr().err


def test_run_on_ros_refuses_what_it_cannot_record(tmp_path, capsys, monkeypatch):
    mission = str(ROOT / "corpus" / "table_6_1_basic.txt")
    assert main(["run", mission, "--ros2", "--trace", str(tmp_path / "t.jsonl")]) == 2
    assert "leave out --trace" in capsys.readouterr().err
    assert main(["run", mission, "--ros2", "--rate", "10"]) == 2
    assert main(["run", mission, "--ros1", "--record", str(tmp_path / "run.mcap")]) == 2
    assert "rosbag (.bag)" in capsys.readouterr().err
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert main(["run", mission, "--ros1", "--record", str(tmp_path / "run.bag")]) == 2
    assert "apt-get install python3-rosbag" in capsys.readouterr().err
    assert main(["run", mission, "--ros2", "--record", str(tmp_path / "missing" / "run.mcap")]) == 2
    with pytest.raises(SystemExit):  # one middleware at a time (argparse says so)
        main(["run", mission, "--ros2", "--ros1"])


def test_a_missing_middleware_says_what_to_install_before_starting_anything(monkeypatch, capsys):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name in ("rclpy", "rospy") else real(name, *a))
    mission = str(ROOT / "corpus" / "table_6_1_basic.txt")
    assert main(["run", mission, "--ros2"]) == 2
    err = capsys.readouterr().err
    assert "pip install 'nlgraph[ros2]'" in err and "starting" not in err
    assert main(["node", "timer", "--ros1"]) == 2
    assert "python3-rospy" in capsys.readouterr().err


def test_a_bug_of_ours_is_one_paragraph_and_exit_70_not_a_traceback(tmp_path, capsys, monkeypatch):
    import nlgraph.cli.common as common

    def broken(*_args, **_kwargs):
        raise IndexError("list index out of range")

    monkeypatch.setattr(common, "compile_mission", broken)
    monkeypatch.delenv("NLGRAPH_DEBUG", raising=False)
    (tmp_path / "m.txt").write_text("move forward\n")
    assert main(["check", str(tmp_path / "m.txt")]) == 70
    err = capsys.readouterr().err
    assert "internal error: IndexError: list index out of range" in err and "a bug in nlgraph" in err
    assert "Traceback" not in err


def test_check_loads_only_what_it_uses(tmp_path):
    """`nlgraph check` starts in about the time its parser's libraries take to import: it does not
    load networkx, the model checker's or the simulator's modules, or the other commands'."""
    mission = tmp_path / "m.txt"
    mission.write_text("move forward for 2 seconds\n")
    probe = ("import sys; from nlgraph.cli import main; code = main(['check', sys.argv[1]]); "
             "print(sorted(m for m in sys.modules if m.split('.')[0] in ('networkx', 'pymunk', 'cv2') "
             "or m.startswith(('nlgraph.cli.', 'nlgraph.sim', 'nlgraph.verify.promela'))))")
    out = subprocess.run([sys.executable, "-c", probe, str(mission)], capture_output=True, text=True, check=True).stdout
    assert out.splitlines()[-1] == "['nlgraph.cli.check', 'nlgraph.cli.common', 'nlgraph.cli.main']"


def test_run_names_a_world_without_a_description_alone(tmp_path, capsys):
    world = tmp_path / "bare.yaml"
    world.write_text("walls:\n  - [0, 0, 100, 0]\nstart: {x: 10, y: 10, heading: 0}\n", encoding="utf-8")
    mission = tmp_path / "m.txt"
    mission.write_text("move forward for 1 second\nstop\n", encoding="utf-8")
    assert main(["run", str(mission), "--world", str(world)]) == 0
    assert "\nworld     bare\n" in capsys.readouterr().out
