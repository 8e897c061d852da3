"""The compiler end to end: sentences, key terms, grammar, blocks, macros, lowering, goldens."""

import json
from pathlib import Path

import pytest

from nlgraph.compiler import compile_mission
from nlgraph.diagnostics import Source
from nlgraph.grammar.keyterms import keyterms
from nlgraph.grammar.lexicon import load_lexicon
from nlgraph.grammar.sentences import sentences

from conftest import CORPUS, ROOT


def texts(text):
    return [s.text for s in sentences(Source("m.txt", text))]


def kinds(text):
    source = Source("m.txt", text)
    sentence = sentences(source)[0]
    terms = keyterms(sentence, source, load_lexicon())
    return [(t.type, t.value) for t in terms]


def compiled(text):
    result = compile_mission(text, "m.txt")
    assert result.ok, [d.message for d in result.diagnostics]
    return result.instructions


# ---- sentences
def test_one_instruction_per_line_without_full_stops():
    assert texts("turn right\nmove forward for 2 seconds\n") == ["turn right", "move forward for 2 seconds"]


def test_a_line_ending_in_a_comma_continues():
    assert texts("while the camera cannot see the orange ball,\nturn the car right 5 degrees.") == [
        "while the camera cannot see the orange ball,\nturn the car right 5 degrees."]


def test_decimals_do_not_split_and_full_stops_do():
    assert texts("move forward for 2.5 seconds. turn left.") == ["move forward for 2.5 seconds.", "turn left."]


def test_a_full_stop_after_a_number_ends_the_sentence():
    assert texts("set the speed to 25. move forward for 2.5 seconds. stop") == [
        "set the speed to 25.", "move forward for 2.5 seconds.", "stop"]


def test_comments_keep_line_numbers():
    source = Source("m.txt", "# world: maze1\n# a note\nturn left\n")
    assert sentences(source)[0].span.line == 3


def test_a_comment_after_an_instruction_that_reads_as_one_is_shown():
    """`stop # and wait 2 seconds` only stops, `move forward # slowly` moves at the usual speed:
    nlgraph says so (W105, at the comment); a comment that is prose, or a whole line commented
    out, is quiet."""
    compiled = compile_mission("move forward 1 foot # then turn left\nstop # done, the car is at the wall\n# turn left\n"
                               "move forward 10 inches # slowly\n")
    warned = [(d.code, d.span.line, d.span.column) for d in compiled.diagnostics if d.code == "W105"]
    assert compiled.ok and warned == [("W105", 1, 23), ("W105", 4, 26)]
    assert "part of an instruction (`slowly`)" in compiled.diagnostics[-1].message
    assert len(compiled.instructions) == 3


def test_a_comment_on_a_line_the_sentence_goes_on_from_is_no_part_of_it():
    """The line ends in a comma, so the sentence goes on in the next line: its comment was read as
    words of the sentence (E208 at `#`, `first` and `leg`)."""
    compiled = compile_mission("move forward for 2 seconds, # the first leg\nturn left\n")
    assert compiled.ok and [i["inst_type"] for i in compiled.instructions] == ["run", "run"]
    assert compiled.instructions[1]["movement"]["direction"] == "left"


def test_a_count_after_several_actions_says_it_repeats_the_last_one_only():
    """"turn left and move forward 5 inches twice" turns once and moves twice: W106 says so, and
    how to repeat both; a count on a sentence's only action, on its first, or on the only action of
    an `otherwise`, is quiet."""
    compiled = compile_mission("turn left and move forward 5 inches twice\nturn left twice\n"
                               "move forward 1 foot 3 times, then turn left\n"
                               "if the forward distance is less than 20 inches, stop, otherwise turn left twice\n")
    warned = [d for d in compiled.diagnostics if d.code == "W106"]
    assert compiled.ok and [(d.span.line, d.span.column) for d in warned] == [(1, 15)]
    assert "repeats only `move forward 5 inches`" in warned[0].message
    assert "`repeat 2 times, turn left and move forward 5 inches`" in warned[0].help
    assert [i["inst_type"] for i in compiled.instructions].count("run") == 1 + 2 + 2 + 3 + 1 + 1 + 2


def programs(text):
    result = compile_mission(text, "m.txt")
    return [{k: v for k, v in i.items() if k != "source"} for i in result.instructions], result.diagnostics


@pytest.mark.parametrize("written,without", [
    ("Follow the left wall, to stop when you see the ball.", "Follow the left wall, stop when you see the ball."),
    ("Back up. Keep for going until you hit the wall.", "Back up. Keep going until you hit the wall."),
    ("move forward for for 2 seconds", "move forward for 2 seconds"),
])
def test_a_word_a_closest_match_ignores_is_left_out_of_every_reading(written, without):
    """W103 says it ignored a word: the program is then the one written without it, every reading
    of the sentence made again (with the word in place, `to stop when` is no `, stop when`: the
    follow would end at the first wall ahead and wait there)."""
    program, notes = programs(written)
    assert [d.code for d in notes if d.severity != "info"].count("W103") == 1
    assert program == programs(without)[0] != []


@pytest.mark.parametrize("text", ["if the camera can is not see the orange ball, turn right 5 degrees",
                                  "when the car can turn right is , do that"])
def test_a_closest_match_never_ignores_a_negation_or_an_action(text):
    """Only `is`, `to` and `for` as written are ignored: not `is not` (the test would be the opposite
    one), nor a term a reading made from other words (`do that` for the condition's action)."""
    program, notes = programs(text)
    assert program == [] and any(d.severity == "error" for d in notes)


def test_a_condition_after_several_actions_says_which_it_guards():
    """`A and B if C` guards B alone (W111 says so, with how to guard both); set off by a comma at
    the end, `A and B, unless C` reads as closing the whole sentence: refused (E208), never one
    reading the user cannot see. Measuring first, or a condition heading what follows, is quiet."""
    compiled = compile_mission("move forward 10 inches and turn left if the camera sees the ball\n"
                               "get the left distance and turn left if it is greater than 40 inches\n"
                               "move forward and turn left, and if you see the ball, stop\n")
    warned = [d for d in compiled.diagnostics if d.code == "W111"]
    assert compiled.ok and [(d.span.line, d.span.column) for d in warned] == [(1, 38)]
    assert "guards only `turn left`" in warned[0].message
    assert "`if the camera sees the ball, move forward 10 inches and turn left`" in warned[0].help
    kinds = [i["inst_type"] for i in compiled.instructions]
    assert kinds[:3] == ["run", "check", "run"]  # the drive is not guarded
    refused = compile_mission("move forward 10 inches and turn left, unless there is a wall on the left\n")
    assert not refused.ok and [d.code for d in refused.diagnostics] == ["E208"]
    assert "does it guard `turn left` only, or `move forward 10 inches` too?" in refused.diagnostics[0].message



def test_an_end_or_a_wait_after_several_actions_says_which_it_is_for():
    """`A and B until C` ends B alone, which makes a bare turn one that goes on: W111 says so, with
    how to repeat them all; `A, B, until C` is refused. Where B reads one way only (a drive that
    goes on anyway, a stop after `when`, a search written first) nothing is said."""
    compiled = compile_mission("move forward for 1 second and turn left until you see the ball\n"
                               "move forward 10 inches and turn left when you see the ball\n"
                               "turn left and move forward until the forward distance is less than 10 inches\n"
                               "move forward and stop when you see the ball\n"
                               "turn the car left, then look for the orange ball by turning right 5 degrees at a time\n")
    warned = [d for d in compiled.diagnostics if d.code == "W111"]
    assert compiled.ok and [(d.span.line, d.span.column) for d in warned] == [(1, 41), (2, 38)]
    assert "ends only `turn left`" in warned[0].message and "waits for the condition only before" in warned[1].message
    assert "`until you see the ball, move forward for 1 second and turn left`" in warned[0].help
    assert [i["inst_type"] for i in compiled.instructions[:4]] == ["run", "run", "loop_wait", "run"]  # not a loop
    refused = compile_mission("move forward 10 inches, turn left, until you see the ball\n")
    assert [d.code for d in refused.diagnostics] == ["E208"]
    assert "does it end `turn left` only, or `move forward 10 inches` too?" in refused.diagnostics[0].message

def test_a_second_if_in_a_branch_says_it_is_nested():
    """`if C, A, and if D, B` tests D only when C held (the branch runs to the sentence's end):
    W112 says so; after a semicolon it is E219; in a loop's body, or as its own sentence, quiet."""
    compiled = compile_mission("if you see the ball, stop, and if the forward distance is less than 10 inches, turn left\n"
                               "while you cannot see the ball, move forward 1 foot and if the forward distance is less "
                               "than 20 inches, turn left\n"
                               "if you see the ball, stop. if the forward distance is less than 10 inches, turn left\n")
    warned = [d for d in compiled.diagnostics if d.code == "W112"]
    assert compiled.ok and [(d.span.line, d.span.column) for d in warned] == [(1, 32)]
    assert "tested only when the first condition held" in warned[0].message
    assert [i["tier"] for i in compiled.instructions[:4]] == [0, 1, 1, 2]  # as it says: the second check nested
    refused = compile_mission("if you see the ball, stop; if the forward distance is less than 10 inches, turn left\n")
    assert [d.code for d in refused.diagnostics] == ["E219"]


def test_and_within_or_says_how_it_groups():
    compiled = compile_mission("if the forward distance is less than 10 inches and the camera can not see the ball "
                               "or the back distance is less than 5 inches, stop\n"
                               "if the forward distance is less than 10 inches or the back distance is less than 5 "
                               "inches, stop\n")
    warned = [d for d in compiled.diagnostics if d.code == "W107"]
    assert compiled.ok and [d.span.line for d in warned] == [1]
    assert warned[0].message.endswith("(the forward distance < 10 in and the camera does not see the ball) or "
                                      "the back distance < 5 in")


# ---- key terms
def test_multi_word_terms_and_negations():
    assert kinds("if the left distance is not greater than 30") == [
        ("IF", "if"), ("VAR", "left_distance"), ("IS", "is not"), ("NOT", "is not"), ("GREATER", "greater"),
        ("THAN", "than"), ("NUMBER", "30.0")]
    assert kinds("the camera cannot see")[1:3] == [("CAN", "cannot"), ("NOT", "cannot")]


@pytest.mark.parametrize("word", ["moving", "goes", "driving", "turns", "stopped", "rotating"])
def test_inflections(word):
    assert kinds(f"{word} left")[0][0] in {"MOVE", "TURN", "STOP"}


@pytest.mark.parametrize("words,value", [("three", 3.0), ("thirty", 30.0), ("thirty five", 35.0),
                                         ("forty-two", 42.0), ("one hundred and twenty", 120.0), ("2.5", 2.5)])
def test_numbers_as_digits_decimals_and_words(words, value):
    assert kinds(f"wait for {words} seconds")[2] == ("NUMBER", repr(value))


def test_the_distance_to_the_wall_is_the_forward_distance():
    assert ("VAR", "forward_distance") in kinds("while the distance to the wall is more than 30 inches")


# ---- instructions
def test_basic_instructions_one_to_one():
    out = compiled("the car should move forward for 2 seconds\nturn right\nstop\n")
    assert [i["inst_type"] for i in out] == ["run", "run", "run"]
    assert out[0]["timer"] == {"inst_count": 0, "time": 2.0}
    assert out[0]["parameters"] == {"count": 1, "timer": {"status": "active", "achieved": False}}
    assert out[1]["movement"] == {"direction": "right", "angle": 90.0}
    assert [i["inst_next"] for i in out] == [1, 2, -1]
    assert all(i["inst_fail_next"] == i["inst_next"] for i in out)


def test_get_and_set():
    out = compiled("get the left distance\nset the measurement value to the left distance\nset the speed of the car to 50")
    assert out[0]["parameters"] == {"count": 0, "node": "ultrasonic", "get_param": "left_distance"}
    assert out[1]["parameters"] == {"count": 0, "node": "message_broker", "set_param": "measurement_value",
                                    "value": "left_distance"}
    assert out[2]["parameters"] == {"count": 0, "node": "movement", "set_param": "speed", "value": 50.0}


def test_if_otherwise_if_otherwise_routing_across_sentences():
    out = compiled("if the forward distance is less than 20 inches, stop\n"
                   "otherwise if the forward distance is less than 40 inches, turn left\n"
                   "otherwise, move forward\nturn right\n")
    assert [(i["inst_type"], i["tier"]) for i in out] == [
        ("check", 0), ("run", 1), ("check_alt", 0), ("run", 1), ("check_fin", 0), ("run", 1), ("run", 0)]
    assert (out[0]["inst_next"], out[0]["inst_fail_next"]) == (1, 2)
    assert (out[2]["inst_next"], out[2]["inst_fail_next"]) == (3, 4)
    assert out[1]["inst_next"] == out[3]["inst_next"] == out[5]["inst_next"] == 6


def test_if_and_otherwise_in_one_sentence():
    out = compiled("if the car can turn left, turn the car left, otherwise turn the car right")
    assert [i["inst_type"] for i in out][-4:] == ["check", "run", "check_fin", "run"]


def test_a_new_sentence_ends_the_conditional():
    out = compiled("if the forward distance is less than 20 inches, stop\nturn left")
    assert out[0]["inst_fail_next"] == 2 and out[1]["inst_next"] == 2 and out[2]["tier"] == 0


def test_also_continues_the_body():
    out = compiled("while the forward distance is greater than 30 inches, move forward.\nalso get the left distance.")
    assert [(i["inst_type"], i["tier"]) for i in out] == [("loop", 0), ("run", 1), ("get", 1)]
    assert out[2]["inst_next"] == 0


def test_while_loop_routes_back_and_out():
    out = compiled("while the left distance is less than 40 units, get the left distance, move the car forward\nstop")
    assert [i["inst_type"] for i in out] == ["loop", "get", "run", "run"]
    assert (out[0]["inst_next"], out[0]["inst_fail_next"]) == (1, 3)
    assert out[2]["inst_next"] == 0


def test_until_is_an_inverted_loop():
    out = compiled("until the camera sees the orange ball, turn the car right 5 degrees")
    assert out[0]["parameters"]["param_1"] == "ball_seen" and out[0]["parameters"]["param_2"] is False


def test_when_waits_on_itself():
    out = compiled("move forward\nwhen the car is 30 inches from the wall, stop")
    assert out[1]["inst_type"] == "loop_wait" and out[1]["inst_next"] == 1 and out[1]["inst_fail_next"] == 2
    assert out[1]["parameters"]["equality"] == "greater"  # waits while farther than 30 inches


@pytest.mark.parametrize("text, waits_while, reading", [
    # driving away from what the distance measures, the rover comes to it by getting farther
    ("move forward and stop 10 inches from the wall behind", ("back_distance", "less", 10.0), "at least"),
    ("move forward until the car is 10 inches from the wall behind it", ("back_distance", "less", 10.0), "at least"),
    ("veer left until you are 12 inches from the wall behind", ("back_distance", "less", 12.0), "at least"),
    ("move backward until you are 40 inches from the wall", ("forward_distance", "less", 40.0), "at least"),
    # toward it, by getting nearer: the reading the thesis's "the car is 40 units from the wall" takes
    ("move forward until you are 10 inches from the wall", ("forward_distance", "greater", 10.0), "at most"),
    ("move backward and stop 10 inches from the wall behind", ("back_distance", "greater", 10.0), "at most"),
    # the drive just before it is a turn, or a counted one: none of this kind takes it away
    ("move forward 1 foot, turn left twice and stop 10 inches from the wall behind", ("back_distance", "greater", 10.0),
     "at most"),
])
def test_a_bare_distance_a_drive_ends_at_is_reached_the_way_the_drive_goes(text, waits_while, reading):
    """`… until the car is 10 inches from the wall behind it` driving forward was read `at most`:
    the wait ended at once (the rover already that near) or never (a drive away only adds to it)."""
    result = compile_mission(text, "m.txt")
    wait = next(i for i in result.instructions if i["inst_type"] == "loop_wait")["parameters"]
    assert (wait["param_1"], wait["equality"], wait["param_2"]) == waits_while
    [w104] = [d for d in result.diagnostics if d.code == "W104"]
    assert f"read as `{reading}`" in w104.message
    assert ("takes the rover away from what the" in w104.message) == (reading == "at least")


def test_trailing_until_moves_waits_and_stops():
    out = compiled("move forward until the forward distance is less than 30 inches")
    assert [i["inst_type"] for i in out] == ["run", "loop_wait", "run"]
    assert out[2]["movement"] == {"direction": "stop"}


def test_nesting_gives_tiers():
    out = compiled("while the camera can not see the ball, get the left distance, "
                   "if the left distance is greater than 50 inches, turn left")
    assert [(i["inst_type"], i["tier"]) for i in out] == [("loop", 0), ("get", 1), ("check", 1), ("run", 2)]
    assert out[3]["inst_next"] == 0 and out[2]["inst_fail_next"] == 0


def test_turn_defaults_and_around():
    out = compiled("turn left\nturn around\nturn right 45 degrees\nturn left for 2 seconds")
    assert [i["movement"].get("angle") for i in out] == [90.0, 180.0, 45.0, None]
    assert out[3]["timer"]["time"] == 2.0 and out[3]["movement"]["then_stop"] is True


def test_pan_directions():
    out = compiled("pan the camera left\npan the camera to the center\nturn the camera up")
    assert [i["pan"]["direction"] for i in out] == ["left", "center", "up"]


def test_every_instruction_has_a_source_span():
    out = compiled("turn left.\nwhile the camera cannot see the orange ball,\nturn the car right 5 degrees.")
    assert out[0]["source"] == {"line": 1, "column": 1, "end_line": 1, "end_column": 10, "text": "turn left"}
    assert out[1]["source"]["line"] == 2 and out[1]["source"]["end_line"] == 3


# ---- macros
def test_avoid_expands_exactly_as_table_4_1():
    out = compiled("the car should avoid the wall")
    shape = [(i["inst_type"], i.get("pan", i.get("movement", {})).get("direction"), i["parameters"].get("get_param"))
             for i in out]
    assert shape == [("run", "left", None), ("get", None, "left_distance"), ("run", "right", None),
                     ("get", None, "right_distance"), ("run", "center", None), ("check", None, None),
                     ("run", "left", None), ("check_fin", None, None), ("run", "right", None)]
    assert out[5]["parameters"]["param_2"] == "right_distance"
    assert all(i["source"].get("macro") == "avoid" for i in out)


def test_can_turn_left_expands_exactly_as_table_4_2():
    out = compiled("if the car can turn left, turn the car left")
    assert [i["inst_type"] for i in out[:4]] == ["run", "get", "run", "check"]
    assert out[0]["pan"] == {"direction": "left"} and out[2]["pan"] == {"direction": "center"}
    assert {k: out[3]["parameters"][k] for k in ("param_1", "param_2", "equality")} == {
        "param_1": "left_distance", "param_2": 30.0, "equality": "greater"}


def test_scans_are_hoisted_before_the_whole_choice():
    out = compiled("if the car can turn left, turn the car left\notherwise if the car can turn right, turn the car right")
    assert [i["inst_type"] for i in out[:6]] == ["run", "get", "run", "run", "get", "run"]
    assert out[6]["inst_type"] == "check" and out[8]["inst_type"] == "check_alt"


def test_follow_the_wall_is_a_real_behaviour():
    out = compiled("while the forward distance is greater than 30 inches, follow the right wall using the measurement value")
    body = out[1:]
    assert body[0]["pan"] == {"direction": "right"}  # the macro faces the pan head to its wall itself
    assert body[1]["parameters"]["get_param"] == "right_distance"
    guard = body[2]["parameters"]
    assert (guard["param_1"], guard["equality"]) == ("forward_distance", "greater")  # looks before moving on
    assert body[3]["parameters"]["param_2"] == "measurement_value"
    assert body[3]["parameters"]["equality"] == "equal"  # at the setpoint (within 0.5 in) it drives straight
    moves = {i["movement"]["direction"] for i in body if i["inst_type"] == "run" and "movement" in i}
    assert moves == {"forward", "veer_right", "veer_left", "stop"}


def test_a_macro_condition_in_a_loop_is_measured_on_every_pass():
    out = compiled("while the car can turn left, move forward")
    loop = next(i for i in out if i["inst_type"] == "loop")
    body = [i for i in out if i["tier"] == 1]
    assert [i["inst_type"] for i in body] == ["run", "run", "get", "run"]  # the move, then the scan again
    assert body[-1]["inst_next"] == loop["inst_count"]


# ---- goldens
@pytest.mark.parametrize("mission", CORPUS, ids=lambda p: p.stem)
def test_corpus_golden(mission: Path):
    result = compile_mission(mission.read_text(encoding="utf-8"), mission.name)
    assert result.ok, [d.message for d in result.diagnostics]
    assert not [d for d in result.diagnostics if d.severity == "warning"]
    golden = json.loads((ROOT / "tests" / "golden" / (mission.stem + ".json")).read_text(encoding="utf-8"))
    assert result.instructions == golden


def test_world_directive():
    assert compile_mission("# world: maze2\nturn left\n").program.world == "maze2"


@pytest.mark.parametrize("header", ["# World: maze2\n# Turning-Radius: 10", "#WORLD:maze2\n# turning radius: 10",
                                    "# world: maze2\n# turning_radius: 10 in"])
def test_a_header_line_is_read_in_any_case_and_spelling_of_its_key(header):
    program = compile_mission(header + "\nturn left\n").program
    assert (program.world, program.turning_radius) == ("maze2", 10.0)


@pytest.mark.parametrize(("text", "line", "fix"), [
    ("# world maze2\nturn left\n", 1, "write `# world: maze2`"),
    ("# turning-radius = 10\nturn left\n", 1, "write `# turning-radius: 10`"),
    ("turn left\n# world: maze2\nturn right\n", 2, "move the line to the top"),
    ("# world: maze1\n# world: maze2\nturn left\n", 2, "keep one of the two lines"),
    ("turn left  # world: maze2\n", 1, "put `# world: maze2` on a line of its own at the top"),
    ("# world: maze1\nturn left # Turning radius 10\n", 2, "put `# turning-radius: 10` on a line of its own"),
])
def test_a_header_line_that_would_be_skipped_as_a_comment_is_an_error(text, line, fix):
    """The mission would run in the open room, or on a rover that pivots, with nothing said."""
    (error,) = compile_mission(text, "m.txt").diagnostics
    assert (error.code, error.severity, error.span.line) == ("E005", "error", line) and fix in error.help


def test_a_header_comment_that_names_a_setting_of_the_run_says_how_to_give_it():
    result = compile_mission("# seed: 3\n# Thesis table 6.1: basic\n# world 2 is harder\nturn left  # the world is big\n")
    (warning,) = result.diagnostics  # prose with a colon, or a word after `world`, is no header line
    assert result.ok and warning.code == "W110" and "--seed 3" in warning.help


def test_until_without_a_comma_belongs_to_the_action_before_it():
    out = compiled("drive forward until the distance to the wall is less than 20 inches, then turn left")
    assert [(i["inst_type"], i["tier"]) for i in out] == [("run", 0), ("loop_wait", 0), ("run", 0), ("run", 0)]
    assert out[2]["movement"] == {"direction": "stop"} and out[3]["movement"]["direction"] == "left"


def test_a_conditional_after_a_comma_nests():
    out = compiled("get the left distance, while the left distance is less than 40 inches, get the left distance, "
                   "move forward")
    assert [(i["inst_type"], i["tier"]) for i in out] == [("get", 0), ("loop", 0), ("get", 1), ("run", 1)]


def test_action_when_condition_waits_first():
    out = compiled("move forward\nstop when the forward distance is less than 30 inches")
    assert [i["inst_type"] for i in out] == ["run", "loop_wait", "run"]
    assert out[2]["movement"] == {"direction": "stop"}


def test_everyday_phrasings():
    assert compiled("back up for 2 seconds")[0]["movement"]["direction"] == "backward"
    wall = compiled("if the wall is closer than 20 inches, stop")[0]["parameters"]
    assert (wall["param_1"], wall["equality"], wall["param_2"]) == ("forward_distance", "less", 20.0)
    assert compiled("turn 90 degrees to the left")[0]["movement"] == {"direction": "left", "angle": 90.0}
    assert compiled("keep going forward until you see the ball")[1]["parameters"]["param_1"] == "ball_seen"


# ---- the fast "what may come next" equals Lark's own answer
from hypothesis import given, settings, strategies as st  # noqa: E402

NEXT_WORDS = ["move", "forward", "if", "the", "left", "distance", "is", "greater", "than", "30", "inches", ",",
              "turn", "and", "while", "camera", "can", "not", "see", "ball", "stop", "otherwise", "follow", "right",
              "wall", "using", "for", "2", "seconds", "twice", "or", "repeat", "3", "times", ":", "keep", "unless",
              "slowly", "at", "percent", "then", "also", "until", "when", "there", "no", "behind"]


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(NEXT_WORDS), min_size=1, max_size=12))
def test_tokens_that_may_come_next_match_lark(words):
    from nlgraph.grammar.parse import _state_tokens, make_parser, term_token

    source = Source("m.txt", " ".join(words))
    for sentence in sentences(source):
        interactive = make_parser().parse_interactive([])
        for term in keyterms(sentence, source, load_lexicon()):
            assert _state_tokens(interactive) == frozenset(interactive.accepts())
            try:
                interactive.feed_token(term_token(term))
            except Exception:  # the sentence does not parse past here: nothing more to compare
                break


def _common_words() -> list[str]:
    from nlgraph.data import read_data

    lexicon = load_lexicon()
    lines = read_data("grammars", "common_words.txt").splitlines()
    return [w for w in lines if w and not w.startswith("#") and (w,) not in lexicon.phrases]


COMMON_WORDS = _common_words()
SLOTS = ["move forward 10 inches {w}", "{w} turn left", "follow the {w} wall", "move forward until the {w} is less "
         "than 10 inches", "repeat {w} 3 times: turn left", "pan the camera {w}", "move forward 10 {w}"]


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(COMMON_WORDS), st.sampled_from(SLOTS))
def test_a_common_english_word_is_never_read_as_a_key_term(word, slot):
    """Whatever English word stands where a key term could: it is never "corrected" into one
    (W101); the sentence runs only if the word is one nlgraph knows (filler or key term)."""
    compiled = compile_mission(slot.format(w=word))
    assert not [d for d in compiled.diagnostics if d.code == "W101" and f"`{word}`" in d.message], compiled.diagnostics


def test_an_edited_lexicon_file_is_read_again(tmp_path):
    import os

    words = tmp_path / "words.yaml"
    words.write_text("terms:\n  - {token: MOVE, values: [scoot], inflect: verb}\n")
    first = load_lexicon((str(words),))
    assert compile_mission("scoot forward for 2 seconds", lexicon=first).ok
    words.write_text("terms:\n  - {token: MOVE, values: [zoom], inflect: verb}\n")
    os.utime(words, ns=(10**18, 10**18))  # a later time stamp, as an editor leaves
    second = load_lexicon((str(words),))
    assert second is not first
    assert compile_mission("zoom forward for 2 seconds", lexicon=second).ok
    assert not compile_mission("scoot forward for 2 seconds", lexicon=second).ok


def test_the_lexicon_is_frozen():
    import dataclasses

    lexicon = load_lexicon()
    with pytest.raises(dataclasses.FrozenInstanceError):
        lexicon.words = frozenset()
    with pytest.raises(TypeError):
        lexicon.phrases[("scoot",)] = (("MOVE", "scoot"),)


def test_compiled_instructions_have_exactly_the_fields_of_the_instruction_type():
    """`nlgraph.instruction.Instruction` is the format: every key the compiler writes is declared
    there with its type, and every required key is present."""
    import typing
    from nlgraph.instruction import Instruction, SourceRef

    hints = typing.get_type_hints(Instruction)
    source_hints = typing.get_type_hints(SourceRef)
    for mission in CORPUS:
        for ins in compile_mission(mission.read_text(encoding="utf-8")).instructions:
            assert Instruction.__required_keys__ <= ins.keys() <= hints.keys(), (mission.stem, ins)
            for key, value in ins.items():
                expected = typing.get_origin(hints[key]) or hints[key]
                assert isinstance(value, dict if expected is SourceRef else expected), (mission.stem, key, value)
            assert ins["source"].keys() <= source_hints.keys()


# ---- the same meaning in two word orders is the same program
ACTIONS = ["stop", "turn left", "move forward 10 inches", "pan the camera right", "move backward for 2 seconds",
           "get the left distance", "turn right 45 degrees"]


def _graph(text):
    compiled = compile_mission(text)
    assert compiled.ok, [d.message for d in compiled.diagnostics]
    return [{k: v for k, v in ins.items() if k != "source"} for ins in compiled.instructions]


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(ACTIONS), st.integers(1, 30), st.sampled_from(ACTIONS))
def test_an_action_after_a_time_waits_first_in_either_word_order(action, seconds, then):
    """`A after N seconds` is `after N seconds, A`: the wait comes first (it once came after A)."""
    unit = "second" if seconds == 1 else "seconds"
    assert _graph(f"{action} after {seconds} {unit}, then {then}") == \
        _graph(f"after {seconds} {unit}, {action}, then {then}") == \
        _graph(f"wait {seconds} {unit}. {action}. {then}")


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["move forward", "turn left 10 degrees", "follow the right wall", "get the left distance"]),
       st.sampled_from(["the forward distance is greater than 20 inches", "the camera can not see the orange ball"]))
def test_keeping_inside_a_loop_is_the_loop(action, condition):
    """`while C, keep A` is `while C, A`: the loop does the keeping (`keep turning left` with no
    angle turns on, where `turn left` is 90°: test_keep_says_how_a_motion_goes_on)."""
    keep = action.replace("move", "moving").replace("turn", "turning").replace("follow", "following")
    keep = keep.replace("get", "getting")
    assert _graph(f"while {condition}, keep {keep}") == _graph(f"while {condition}, {action}")


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["follow the right wall", "follow the left wall using the measurement value", "follow the maze",
                        "avoid the wall"]),
       st.sampled_from(["the forward distance is less than 20 inches", "the camera sees the orange ball",
                        "the right distance is greater than 50 inches"]),
       st.booleans())
def test_a_macro_until_a_condition_repeats_its_step_until_then(action, condition, keep):
    """`follow the right wall until C` is `until C, follow the right wall`: the step again and again
    until C (it was the whole standalone follow, then a wait for C that a stopped rover never ends)."""
    said = action.replace("follow", "keep following").replace("avoid", "keep avoiding") if keep else action
    assert _graph(f"{said} until {condition}") == _graph(f"until {condition}, {action}")


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(ACTIONS + ["turn left", "move forward", "follow the right wall"]),
       st.sampled_from(["the forward distance is less than 20 inches", "the camera sees the orange ball",
                        "the car can turn left"]))
def test_a_condition_before_or_after_its_action_is_the_same_program(action, condition):
    """`A unless C` = `unless C, A` = `if not C, A`; `A when C` = `when C, A` (`turn left when C`
    once turned until C)."""
    assert _graph(f"{action} unless {condition}") == _graph(f"unless {condition}, {action}") == \
        _graph(f"if not {condition}, {action}")
    assert _graph(f"{action} when {condition}") == _graph(f"when {condition}, {action}") == \
        _graph(f"{action}, when {condition}")  # a comma before a last condition changes nothing
    assert _graph(f"{action}, if {condition}") == _graph(f"{action} only if {condition}") == \
        _graph(f"if {condition}, {action}")


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(["moving forward", "turning right 5 degrees", "following the right wall", "following the maze"]),
       st.sampled_from(["the forward distance is less than 20 inches", "the camera sees the orange ball"]))
def test_keep_unless_is_keep_until(action, condition):
    """`keep A unless C` says how long to keep A: until C. Read as one `if not C` test, the rover
    started A and the mission ended at once."""
    assert _graph(f"keep {action} unless {condition}") == _graph(f"keep {action} until {condition}")
    assert _graph(f"unless {condition}, keep {action}") == _graph(f"until {condition}, keep {action}")


def test_keep_says_how_a_motion_goes_on():
    """`keep turning left` turns on (it turned 90°, the default angle); `keep moving forward for 3
    seconds` is the timed move (it was E203); `keep turning right 5 degrees` alone still asks until when."""
    turn = compile_mission("keep turning left").instructions
    assert turn[0]["movement"] == {"direction": "left"}
    assert _graph("keep moving forward for 3 seconds") == _graph("move forward for 3 seconds")
    looped = compile_mission("while the camera does not see the ball, keep turning left").instructions
    assert looped[1]["movement"] == {"direction": "left"}  # turning on between tests, not 90° at a time
    assert not compile_mission("keep turning right 5 degrees").ok


def test_a_users_lexicon_can_refuse_a_word(tmp_path):
    """A REFUSED entry makes its word an error wherever it stands, with the entry's value as the
    help, or a help of its own when the entry gives none."""
    words = tmp_path / "words.yaml"
    words.write_text('terms:\n  - {token: REFUSED, value: "say how far", values: [somewhat]}\n'
                     '  - {token: REFUSED, values: [somehow]}\n', encoding="utf-8")
    lexicon = load_lexicon((str(words),))
    for text, help_text in (("move forward somewhat", "say how far"), ("turn left somehow", "a lexicon refuses")):
        result = compile_mission(text, lexicon=lexicon)
        assert not result.ok and result.diagnostics[0].code == "E208", result.diagnostics
        assert help_text in result.diagnostics[0].help


MOTIONS_WITH_AMOUNTS = ["move forward 10 inches", "move backward for 2 seconds", "turn left 45 degrees",
                        "turn right 30 degrees", "turn around", "move forward 2 feet"]


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(MOTIONS_WITH_AMOUNTS), st.sampled_from(["move forward", "turn left", "turn right", "move backward"]))
def test_again_repeats_only_what_it_can_see(motion, bare):
    """`again` after a motion with its own amount adds nothing; after a bare motion whose last
    mention in the paragraph had an amount it is an error (it turned 90° or drove with no end, not
    the motion as before), and after one whose last mention was bare too it reads as said."""
    assert _graph(f"{motion} again") == _graph(motion)
    with_amount = compile_mission(f"{bare} 20 degrees. stop. {bare} again." if bare.startswith("turn")
                                  else f"{bare} 20 inches. stop. {bare} again.")
    assert not with_amount.ok and with_amount.diagnostics[0].code == "E208"
    assert "again" in with_amount.diagnostics[0].help
    if bare.startswith("turn"):  # (a bare move has no end, so `… stop` would replace it at once: V211)
        assert _graph(f"{bare}. move forward 1 foot. {bare} again") == _graph(f"{bare}. move forward 1 foot. {bare}")
        # in one sentence too: the amount of the clause after it (`wait 2 seconds`) is not the turn's
        assert _graph(f"{bare}, wait 2 seconds, then {bare} again") == _graph(f"{bare}, wait 2 seconds, then {bare}")


@pytest.mark.parametrize("token", ["NUMBER", "COUNT", "PACE"])
def test_a_users_lexicon_term_read_as_a_number_must_give_one(tmp_path, token):
    """A NUMBER, COUNT or PACE entry whose value is no number is a located lexicon error (E001),
    not an internal error when a sentence uses it."""
    words = tmp_path / "words.yaml"
    words.write_text(f'terms:\n  - {{token: {token}, value: "zz", values: [zork]}}\n', encoding="utf-8")
    from nlgraph.diagnostics import CompileError

    with pytest.raises(CompileError) as raised:
        load_lexicon((str(words),))
    problem = raised.value.diagnostics[0]
    assert (problem.code, problem.span.line) == ("E001", 2) and f"`{token}` term needs a number" in problem.message


@pytest.mark.parametrize(("entry", "words"), [("{token: MOVE, values: [scoot], inflcet: verb}", "no key 'inflcet'"),
                                              ("{token: MOVE, values: [scoot], inflect: verbs}", "not 'verbs'")])
def test_a_users_lexicon_term_with_a_key_it_does_not_know_is_an_error(tmp_path, entry, words):
    """Dropped, the key left out `scooting`: the mission then failed on a word the file seemed to add."""
    from nlgraph.diagnostics import CompileError

    (tmp_path / "words.yaml").write_text(f"terms:\n  - {entry}\n", encoding="utf-8")
    with pytest.raises(CompileError) as raised:
        load_lexicon((str(tmp_path / "words.yaml"),))
    problem = raised.value.diagnostics[0]
    assert (problem.code, problem.span.line) == ("E001", 2) and words in problem.message


def test_every_key_of_the_macro_file_is_one_it_reads(monkeypatch):
    import nlgraph.ir.expand as expand
    from nlgraph.diagnostics import CompileError

    assert expand.load_macros()  # the shipped file: its every key is read (or is the thesis's, for readers)
    with pytest.raises(CompileError, match="no key `bdoy`"):
        expand._macro("avoid", {"bdoy": "stop", "description": "x"})


# (unit word, its size in the kind's base unit, the kind's field in the instruction)
_UNITS_OF_A_KIND = {"distance": [("feet", 12.0), ("inches", 1.0), ("cm", 0.393700787), ("yards", 36.0)],
                    "time": [("minutes", 60.0), ("seconds", 1.0), ("ms", 0.001)]}


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(sorted(_UNITS_OF_A_KIND)), st.integers(0, 3), st.integers(0, 3), st.integers(1, 40),
       st.integers(1, 40), st.sampled_from(["", "and ", "("]))
def test_two_amounts_of_a_kind_are_a_sum_only_as_a_compound_amount(kind, first, second, a, b, joiner):
    """`2 feet 6 inches` is 30 in; `2 feet 24 inches`, `2 feet (24 inches)`, `2 feet (6 inches)` are
    errors: a slip, a restatement or an aside, never silently added."""
    units = _UNITS_OF_A_KIND[kind]
    (big, big_size), (small, small_size) = units[first % len(units)], units[second % len(units)]
    action = "move forward" if kind == "distance" else "wait"
    text = f"{action} {a} {big} {joiner}{b} {small}{')' if joiner == '(' else ''}."
    compiled = compile_mission(text)
    compound = joiner != "(" and small_size < big_size and b * small_size < big_size
    assert compiled.ok == compound, text
    if compound:
        said = compiled.instructions[0]
        amount = said["movement"]["distance"] if kind == "distance" else said["timer"]["time"]
        assert abs(amount - (a * big_size + b * small_size)) < 1e-4 * a * big_size, (text, amount)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 3), st.integers(1, 40), st.integers(1, 40), st.booleans(), st.booleans())
def test_a_unit_said_once_is_both_comparisons_of_a_quantity(unit, a, b, first, joined_by_or):
    """`more than 30 and less than 50 cm` compares with 30 cm and 50 cm, whichever amount carries
    the unit (read alone, the bare one was inches)."""
    word, size = _UNITS_OF_A_KIND["distance"][unit]
    amounts = (f"{a} {word}", f"{b}") if first else (f"{a}", f"{b} {word}")
    joiner = "or" if joined_by_or else "and"
    compiled = compile_mission(f"if the left distance is more than {amounts[0]} {joiner} less than {amounts[1]}, stop")
    assert compiled.ok, [d.message for d in compiled.diagnostics]
    test = next(ins["parameters"] for ins in compiled.instructions if ins["inst_type"] == "check")
    values = sorted(c["param_2"] for c in test["any" if joined_by_or else "all"])
    assert values == pytest.approx(sorted((a * size, b * size)), rel=1e-6)
    assert "W108" not in [d.code for d in compiled.diagnostics]


@pytest.mark.parametrize("text, said", [("follow the right wall slowly until the camera sees the ball", "follow the right wall"),
                                        ("follow the maze at 30 percent", "follow the maze")])
def test_a_speed_word_on_a_macro_says_to_set_the_speed(text, said):
    (error,) = compile_mission(text).diagnostics
    assert error.code == "E213" and f"cannot go with `{said}`" in error.message
    assert f"`set the speed to 30. {said}`" in error.help


def test_a_time_or_a_condition_waits_on_both_at_once():
    """`move forward for 5 seconds or until C` is the drive going on, one wait on its timer and C
    together, then a stop; a timed wait the same without the drive and the stop."""
    drive, timer, wait, stop = compile_mission("move forward for 5 seconds or until the front distance is less than "
                                               "20 inches, whichever comes first").instructions
    assert drive["movement"] == {"direction": "forward"} and drive["parameters"]["count"] == 0
    assert timer["timer"] == {"inst_count": 1, "time": 5.0} and timer["parameters"]["timer"]["status"] == "inactive"
    assert wait["inst_type"] == "loop_wait" and wait["parameters"]["all"] == [
        {"param_1": "timer_1", "param_2": False, "equality": "equal"},
        {"param_1": "forward_distance", "param_2": 20.0, "equality": "greater_equal", "unit": "in"}]
    assert stop["movement"] == {"direction": "stop"}
    timer, wait = compile_mission("wait 3 seconds or until the camera sees the ball").instructions
    assert wait["parameters"]["all"][1] == {"param_1": "ball_seen", "param_2": False, "equality": "equal"}


@pytest.mark.parametrize("text", ["move forward until the camera sees the ball or for 5 seconds",
                                  "move forward until the camera sees the ball or after 5 seconds, whichever comes first",
                                  "move forward until the camera sees the ball or 5 seconds",
                                  "move forward until the camera sees the ball or 5 seconds have passed"])
def test_the_time_may_come_after_the_condition(text):
    def program(mission):
        return [{k: v for k, v in i.items() if k != "source"} for i in compile_mission(mission).instructions]

    assert program(text) == program("move forward for 5 seconds or until the camera sees the ball")


@pytest.mark.parametrize("text", [
    "move forward for 5 seconds or until the camera sees the ball",
    "pan the camera left\nmove forward for 5 seconds or until the left distance is greater than 50 inches",  # re-measured
    "move forward for 5 seconds or until there is no wall on the left",  # a macro's condition, with its prelude
    "follow the maze for 5 seconds or until the camera sees the ball",
    "wait 5 seconds or until the car can turn left",
])
def test_the_time_of_a_time_or_a_condition_is_in_the_test_that_ends_it(text):
    """A wait whose condition needs measuring becomes a loop that measures it: that loop once lost
    the time, so `explain` said "for at most 5 s" and the rover waited for ever."""
    from nlgraph.conditions import comparisons

    instructions = compile_mission(text).instructions
    (timer,) = [i for i in instructions if i.get("timer", {}).get("time") == 5.0]
    tests = [i for i in instructions if i["inst_type"] in ("loop", "loop_wait")
             and {"param_1": f"timer_{timer['inst_count']}", "param_2": False, "equality": "equal"}
             in list(comparisons(i["parameters"]))]
    assert len(tests) == 1 and tests[0]["inst_count"] > timer["inst_count"]


@pytest.mark.parametrize("text, fix", [
    ("turn left for 3 seconds until the camera sees the ball", "`turn left for 3 seconds or until …`"),
    ("drive forward for 5 seconds while the camera does not see the ball", "`move forward for 5 seconds or while …`"),
])
def test_a_time_then_until_asks_which_end_and_shows_the_or(text, fix):
    """A timed turn before `until` was read as 3-second turns again and again until the ball was seen."""
    (error,) = compile_mission(text).diagnostics
    assert error.code == "E224" and "that long, or until the condition holds?" in error.message
    assert f"to stop at whichever comes first, say `or`: {fix}" in error.help


@pytest.mark.parametrize("text, column, said", [
    ("move forward 2 feet or until the front distance is less than 20 inches", 21, "not on a length or an angle"),
    ("turn left 90 degrees or until the camera sees the ball", 22, "not on a length or an angle"),
    ("for 5 seconds or until the camera sees the ball, move forward", 15, "needs the action it bounds written first"),
    ("move forward for 5 seconds or if the camera sees the ball, stop", 28, "does not say when to stop"),
    ("move forward for 5 seconds, whichever comes first", 29, "no such `or until` comes before it"),
])
def test_an_amount_or_a_condition_that_cannot_be_waited_on_is_refused_at_the_or(text, column, said):
    """Read as either half alone, each would be a different program."""
    (error,) = compile_mission(text).diagnostics
    assert (error.code, error.span.column) == ("E208", column) and said in error.help


def test_a_value_is_set_only_from_a_quantity_of_its_kind():
    """A number in the wrong unit was E302 (`set the speed to 30 inches`), a variable was not: the
    speed took the left distance's inches as a percent, the measurement value the speed's percent."""
    (error,) = compile_mission("set the speed to the left distance").diagnostics
    assert error.code == "E302" and "percent of top speed and the left distance a distance in inches" in error.message
    assert compile_mission("pan the camera left\nget the left distance\n"
                           "set the measurement value to the left distance").ok


@pytest.mark.parametrize("text, reading", [
    ("turn left half a turn", "turn left 180°"),
    ("turn right a quarter of a turn", "turn right 90°"),
    ("move forward for a quarter of a second", "move forward for 0.25 s"),
    ("if the left distance is less than 40 turn left", "if the left distance < 40"),  # no unit of 14,400°
])
def test_a_fraction_of_a_turn_is_that_much_of_360_degrees_and_only_after_a_fraction(text, reading):
    from nlgraph.cli.explain import explained_text

    result = compile_mission(text)
    assert result.ok, result.diagnostics
    assert reading in explained_text("m", result)
