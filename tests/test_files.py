"""What users get back from the files they write — lexicons, worlds, instruction arrays — and from
the commands that make or explain them: a located error for each kind of mistake."""

import json

import pytest

from nlgraph.cli import main
from nlgraph.diagnostics import CompileError
from nlgraph.grammar.lexicon import load_lexicon
from nlgraph.sim.world import parse_world

from conftest import ROOT


@pytest.mark.parametrize("text,words", [
    ("terms: [\n", "not valid YAML"),
    ("words: [a]\n", "only `terms:` and `filler:`"),
    ("terms: 5\n", "`terms` must be a list"),
    ("terms:\n  - {token: MOVE}\n", "needs `values"),
    ("terms:\n  - {tokens: MOVE, values: [scoot]}\n", "`tokens` must be a list"),
    ("terms:\n  - {values: [scoot]}\n", "has no `token:`"),
    ("terms:\n  - {token: FLY, values: [soar]}\n", "unknown token `FLY`"),
    ("terms:\n  - {token: INCHES, scale: -2, values: [hands]}\n", "`scale` must be a positive number"),
    ("terms:\n  - {token: NOT, values: [no]}\n", "not as text"),
    ("filler: [5]\n", "not text"),
    ("filer: [um]\n", "not 'filer': did you mean `filler`?"),
])
def test_lexicon_file_mistakes(tmp_path, text, words):
    path = tmp_path / "mine.yaml"
    path.write_text(text)
    with pytest.raises(CompileError) as error:
        load_lexicon((str(path),))
    d = error.value.diagnostics[0]
    assert words in d.message and d.file == str(path) and d.help and d.span.line >= 1


def test_a_missing_lexicon_file_is_reported(tmp_path):
    with pytest.raises(CompileError) as error:
        load_lexicon((str(tmp_path / "nowhere.yaml"),))
    assert "cannot read lexicon file" in error.value.diagnostics[0].message


ROOM = "walls:\n  - [0, 0, 200, 0]\n  - [0, 0, 0, 200]\n"


@pytest.mark.parametrize("text,words", [
    ("[1, 2]\n", "a world file is a mapping"),
    ("walls: [[0, 0, 10, 0]]\nboxes: [5]\nstart: {x: 5, y: 5}\n", "each box is"),
    ("walls: [[0, 0, 10, 0]]\nboxes: [{x: 1, y: 1, width: 0, height: 3}]\nstart: {x: 50, y: 50}\n", "greater than zero"),
    (ROOM + "ball: 3\nstart: {x: 50, y: 50}\n", "`ball` is"),
    (ROOM + "ball: {x: 50, y: 90, radius: 500}\nstart: {x: 50, y: 50}\n", "radius must be at most"),
    (ROOM + "start: 7\n", "needs a `start"),
    (ROOM + "start: {x: 50, y: 50}\ngoal: 3\n", "`goal` is"),
    (ROOM + "start: {x: 50, y: 50}\ngoal: {x_min: 9, y_min: 0, x_max: 1, y_max: 5}\n", "empty"),
    ("name: void\nstart: {x: 50, y: 50}\n", "no walls or boxes"),
    (ROOM + "start: {x: 50, y: 50}\nwall_thickness: 30\n", "at most 24"),
    (ROOM + "boxes: [{x: 40, y: 40, width: 20, height: 20}]\nstart: {x: 50, y: 50}\n", "against a box"),
    (ROOM + "ball: {x: 2, y: 90}\nstart: {x: 50, y: 50}\n", "ball at (2, 90) (radius 4 in) is inside or against the wall"),
    (ROOM + "boxes: [{x: 80, y: 80, width: 20, height: 20}]\nball: {x: 90, y: 90}\nstart: {x: 50, y: 50}\n",
     "inside or against a box"),
    (ROOM + "ball: {x: 50, y: 58}\nstart: {x: 50, y: 50, heading: 90}\n", "touches the rover at its start (50, 50)"),
    (ROOM + "ball: {x: 58, y: 50}\nstart: {x: 50, y: 50, heading: 0}\n", "touches the rover at its start"),
])
def test_world_file_mistakes(text, words):
    with pytest.raises(CompileError) as error:
        parse_world(text, "w.yaml")
    d = error.value.diagnostics[0]
    assert words in d.message and d.file == "w.yaml" and d.help


@pytest.mark.parametrize("element,words", [
    ({"param_1": "lefty_distance", "param_2": 3, "equality": "less"}, "not a variable nlgraph knows"),
    ({"param_1": "left_distance", "param_2": "nope", "equality": "less"}, "not a variable nlgraph knows"),
    ({"param_1": "left_distance", "param_2": 3, "equality": "about"}, "`parameters.equality` must be one of"),
    ({"param_2": 3, "equality": "less"}, "needs `parameters.param_1`"),
    ({"param_1": "left_distance", "equality": "less"}, "needs `parameters.param_2`"),
    ({"any": [{"param_1": "left_distance", "param_2": 3, "equality": "less"}]}, "at least two conditions"),
])
def test_instruction_condition_mistakes(tmp_path, capsys, element, words):
    check = {"tier": 0, "inst_type": "check", "inst_count": 0, "inst_next": 1, "inst_fail_next": 1,
             "parameters": {"count": 0, **element}}
    stop = {"tier": 1, "inst_type": "run", "inst_count": 1, "inst_next": -1, "inst_fail_next": -1,
            "movement": {"direction": "stop"}, "parameters": {"count": 1, "movement": {"status": "active", "achieved": False}}}
    path = tmp_path / "i.json"
    path.write_text(json.dumps([check, stop]))
    assert main(["check", "--instructions", str(path)]) == 1
    assert words in capsys.readouterr().out


def test_explain_json_lists_each_sentence(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("get the left distance\nturn left if the left distance is greater than 30 inches\n")
    assert main(["explain", str(mission), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [s["line"] for s in report["steps"]] == [1, 2]
    assert report["steps"][1]["reading"].startswith("if the left distance > 30 in:")
    assert report["steps"][1]["instructions"] == [1, 2]


def test_explain_refuses_a_mission_with_errors(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("move forward a bit\n")
    assert main(["explain", str(mission)]) == 1
    assert "E208" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [
    ["worlds", "generate", "room", "--size", "240x200", "--boxes", "4", "--seed", "3"],
    ["worlds", "generate", "variant", "obstacle", "--scale", "1.25", "--seed", "1"],
    ["worlds", "generate", "variant", "maze2", "--jitter", "2", "--seed", "1"],
])
def test_generated_worlds_load(tmp_path, capsys, argv):
    from nlgraph.sim.world import load_world

    out = tmp_path / "w.yaml"
    assert main([*argv, "-o", str(out)]) == 0
    world = load_world(str(out))
    assert world.walls and world.start and "wrote" in capsys.readouterr().err


@pytest.mark.parametrize("corridor,noted", [("32", True), ("30-60", True), ("34", False), ("36-60", False)])
def test_a_maze_narrower_than_the_macros_find_their_way_in_is_written_with_a_note(tmp_path, capsys, corridor, noted):
    out = tmp_path / "w.yaml"
    assert main(["worlds", "generate", "maze", "--corridor", corridor, "--seed", "1", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert ("corridors of 34 in and wider" in err) is noted and "wrote" in err and out.exists()


@pytest.mark.parametrize("argv,words", [
    (["worlds", "generate", "maze", "--size", "50x2"], "1 to 40"),
    (["worlds", "generate", "maze", "--corridor", "5"], "--corridor"),
    (["worlds", "generate", "room", "--size", "10x10"], "a room is"),
    (["worlds", "generate", "room", "--boxes", "99"], "--boxes"),
    (["worlds", "generate", "variant", "atlantis"], "built-in world"),
    (["worlds", "generate", "variant", "maze1", "--scale", "9"], "--scale"),
    (["worlds", "generate", "maze", "--seed", "-3"], "--seed"),
])
def test_bad_generation_flags(capsys, argv, words):
    assert main(argv) == 2
    assert words in capsys.readouterr().err


@pytest.mark.parametrize("argv,words", [
    (["--seeds", "x-y"], "--seeds takes ranges"),
    (["--seeds", "0-2", "--trace", "t.jsonl"], "--trace and --plot record one run"),
    (["--seeds", "0-2", "--jobs", "0"], "--jobs"),
    (["--jobs", "0"], "--jobs must be from 1 to 64"),  # one run: the option is not ignored in silence
])
def test_bad_batch_flags(tmp_path, capsys, argv, words):
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n")
    assert main(["run", str(mission), *argv]) == 2
    assert words in capsys.readouterr().err


@pytest.mark.parametrize("argv,words", [
    (["--fps", "20"], "--fps needs --video OUT.mp4 or --gif OUT.gif"),
    (["--speed", "4"], "--speed needs --video"),
    (["--rate", "2"], "--rate needs --live, --ros2 or --ros1"),
    (["--port", "9000"], "--port needs --live"),
    (["--seed", "3", "--seeds", "0-1"], "--seed is one run's seed"),
    (["--world", "open", "--worlds", "open"], "--world names one run's world"),
])
def test_an_option_the_run_does_not_use_is_a_usage_error(tmp_path, capsys, argv, words):
    """Never ignored in silence: the user meant something by it."""
    mission = tmp_path / "m.txt"
    mission.write_text("stop\n")
    assert main(["run", str(mission), *argv]) == 2
    assert words in capsys.readouterr().err


def test_a_mission_may_name_a_world_file_beside_it(tmp_path, capsys):
    (tmp_path / "hall.yaml").write_text("name: hall\nwalls:\n  - [0, 0, 0, 500]\n  - [48, 0, 48, 500]\n"
                                        "start: {x: 24, y: 10, heading: 90}\n")
    mission = tmp_path / "m.txt"
    mission.write_text("# world: hall.yaml\nmove forward for 1 second\n")
    assert main(["run", str(mission), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["world"] == "hall"


def test_a_world_line_that_names_no_world_is_an_error_at_the_line(tmp_path, capsys):
    """`# world: Maze2` passed check, and run stopped at an error placed in no file (`Maze2:1:1`); now
    both say it at the line. A world file beside the mission is found."""
    (tmp_path / "m.txt").write_text("# a mission\n# world: Maze2\nturn left\n")
    assert main(["check", str(tmp_path / "m.txt")]) == 1
    out = capsys.readouterr().out
    assert "m.txt:2:10: error[E011]: no world named `Maze2` (world names keep their case: `maze2`)" in out
    assert main(["run", str(tmp_path / "m.txt"), "--world", "maze2"]) == 0  # the world given stands in for the line
    (tmp_path / "mine.yaml").write_text((ROOT / "nlgraph" / "sim" / "worlds" / "open.yaml").read_text())
    (tmp_path / "m.txt").write_text("# world: mine.yaml\nturn left\n")
    assert main(["run", str(tmp_path / "m.txt")]) == 0


def test_a_ball_just_clear_of_the_rovers_side_is_a_world():
    # the rover is 10 in long and 7 wide: beside it (heading north) a ball 8 in east is clear, ahead 8 in is not
    beside = parse_world(ROOM + "ball: {x: 58, y: 50}\nstart: {x: 50, y: 50, heading: 90}\n", "w.yaml")
    assert beside.ball is not None and beside.ball.x == 58


def test_a_number_in_exponent_form_is_a_number():
    # PyYAML (YAML 1.1) reads `2e2` as the string '2e2'; a user means 200, as YAML 1.2 does
    world = parse_world("walls:\n  - [0, 0, 2e2, 0]\nstart: {x: 5e1, y: 50}\n", "w.yaml")
    assert world.walls[0].x2 == 200 and world.start.x == 50
