"""What a sentence leaves unsaid, taken from the motion under way before it, wherever the sentence
puts it (after the motion in its sentence, in the next sentence, in a loop's head before it): a
wait reads the way the drive goes, `keep going` and `keep turning` go on the same way, a bare turn
before `when` turns until then. Each of these was once read otherwise and exited 0, or refused."""

import pytest
from hypothesis import given, settings, strategies as st

from nlgraph.compiler import compile_mission
from nlgraph.verify import verify_instructions


def compile_ok(text):
    result = compile_mission(text, "m.txt")
    assert result.ok, [d.message for d in result.diagnostics]
    return result


def findings(result) -> list[str]:
    """The codes of every diagnostic `nlgraph check` reports: the compiler's and the verifier's."""
    return [d.code for d in result.diagnostics + verify_instructions(result.instructions, result.source)]


def compared(instruction):
    parameters = instruction["parameters"]
    return parameters["param_1"], parameters["equality"], parameters["param_2"]


def drives(instructions):
    return [i["movement"]["direction"] for i in instructions
            if i["inst_type"] == "run" and i.get("movement", {}).get("direction") in ("forward", "backward")]


@pytest.mark.parametrize("text, waits_while, reading", [
    # the next sentence's wait, while the drive before it goes on
    ("Move backward. When you are 30 inches from the wall, stop.", ("forward_distance", "less", 30.0), "at least"),
    ("Move backward. Stop when you are 30 inches from the wall.", ("forward_distance", "less", 30.0), "at least"),
    ("Back up. Wait until you are 2 feet from the wall. Stop.", ("forward_distance", "less", 24.0), "at least"),
    ("Move forward. When you are 30 inches from the wall behind, stop.", ("back_distance", "less", 30.0), "at least"),
    ("Back up. Keep going until you are 30 inches from the wall.", ("forward_distance", "less", 30.0), "at least"),
    # toward it, or after a drive that has ended: nearer, as everywhere else
    ("Move backward. When you are 30 inches from the wall behind, stop.", ("back_distance", "greater", 30.0), "at most"),
    ("Move backward for 2 seconds. When you are 30 inches from the wall, stop.", ("forward_distance", "greater", 30.0),
     "at most"),
])
def test_a_wait_in_the_next_sentence_reads_the_way_the_drive_goes(text, waits_while, reading):
    """`Move backward. When you are 30 inches from the wall, stop.` waited for the forward distance
    to *fall* to 30 in: driving backward it only grows, so the wait ended at once or never."""
    result = compile_ok(text)
    wait = next(i for i in result.instructions if i["inst_type"] == "loop_wait")
    assert compared(wait) == waits_while
    [w104] = [d for d in result.diagnostics if d.code == "W104"]  # one warning, and it says the reading taken
    assert f"read as `{reading}`" in w104.message
    assert "V215" not in findings(result)  # nothing left that waits the wrong way


@pytest.mark.parametrize("text, loops_while", [
    ("Until you hit the wall, keep backing up.", ("back_distance", "greater_equal", 10.0)),
    ("While you have not hit the wall, back up.", ("back_distance", "greater_equal", 10.0)),
    ("Until you hit the wall, move backward 2 inches.", ("back_distance", "greater_equal", 10.0)),
    ("Until you are 30 inches from the wall, move backward.", ("forward_distance", "less", 30.0)),
    ("Move backward. Until you are 30 inches from the wall, keep going.", ("forward_distance", "less", 30.0)),
    ("Until you hit the wall, move forward.", ("forward_distance", "greater_equal", 10.0)),
])
def test_a_loop_head_before_its_drive_reads_the_way_the_drive_goes(text, loops_while):
    """`Until you hit the wall, keep backing up.` looped while the wall *ahead* was more than 10 in
    away: backing up, that holds for ever, and the rover backed into the wall behind."""
    loop = next(i for i in compile_ok(text).instructions if i["inst_type"] == "loop")
    assert compared(loop) == loops_while


def test_a_sentence_that_waits_before_it_drives_reads_the_wall_ahead():
    """`When you hit the wall, back up.` backs up after the wait: the drive under way while it waits
    is not the backward one."""
    wait = next(i for i in compile_ok("Move forward. When you hit the wall, back up.").instructions
                if i["inst_type"] == "loop_wait")
    assert compared(wait) == ("forward_distance", "greater_equal", 10.0)


@pytest.mark.parametrize("text, directions", [
    ("Back up. Keep going.", ["backward", "backward"]),
    ("Back up and keep moving until you hit the wall.", ["backward", "backward"]),
    ("Back up. Wait 2 seconds. Keep going until you hit the wall.", ["backward", "backward"]),
    ("Turn left. Keep going.", ["forward"]),  # the drive after a turn: forward, as `move` alone is
    ("Back up 1 foot. Turn left. Keep going until you hit the wall.", ["backward", "forward"]),
    ("Move backward. Keep going forward until you hit the wall.", ["backward", "forward"]),  # said outright
    ("Back up. Keep going 2 feet backward.", ["backward", "backward"]),
    ("Back up 1 foot. Move 1 foot at a time until you hit the wall.", ["backward", "forward"]),  # `move`, as said
    # the other branch, where the rover did not back up
    ("If the forward distance is less than 10 inches, back up 1 foot, otherwise keep going.", ["backward", "forward"]),
    ("If the forward distance is less than 10 inches, back up 1 foot. Otherwise keep going.", ["backward", "forward"]),
])
def test_keep_going_goes_on_the_way_the_rover_was_driving(text, directions):
    """`Back up. Keep going until you are 30 inches from the wall.` drove forward (V211: the backing
    up was replaced at once), and in a loop's body it did so with no error at all."""
    result = compile_mission(text, "m.txt")
    assert not [d for d in result.diagnostics if d.severity == "error"], [d.message for d in result.diagnostics]
    assert drives(result.instructions) == directions


SENSED = {"the wall": "forward_distance", "the wall behind": "back_distance"}
RECEDES = {"forward": "back_distance", "backward": "forward_distance"}
FORMS = ["Move {d} until you are {n} inches from {wall}.",
         "Move {d}. When you are {n} inches from {wall}, stop.",
         "Move {d}. Stop when you are {n} inches from {wall}.",
         "Move {d}. Wait until you are {n} inches from {wall}. Stop.",
         "Move {d}. Keep going until you are {n} inches from {wall}."]


@settings(max_examples=120, deadline=None)
@given(st.sampled_from(FORMS), st.sampled_from(["forward", "backward"]), st.sampled_from(list(SENSED)),
       st.integers(5, 120))
def test_every_form_of_a_drive_and_its_distance_waits_for_the_same_thing(form, direction, wall, inches):
    """However the wait is placed, it ends when the drive brings the rover to the distance: by
    growing if the drive leaves what the sensor measures, by falling if it nears it."""
    result = compile_ok(form.format(d=direction, n=inches, wall=wall))
    wait = next(i for i in result.instructions if i["inst_type"] == "loop_wait")
    grows = RECEDES[direction] == SENSED[wall]
    assert compared(wait) == (SENSED[wall], "less" if grows else "greater", float(inches))
    assert set(drives(result.instructions)) == {direction}


@pytest.mark.parametrize("text, turns", [
    ("Turn right. Keep turning until you see the ball.", ["right", "right"]),
    ("Turn right and keep turning until you see the ball.", ["right", "right"]),
    ("Turn the car to the left. Keep rotating until you see the ball.", ["left", "left"]),
    ("Turn right 5 degrees. Keep turning until you see the ball.", ["right", "right"]),
    ("Turn right. Keep turning 5 degrees to the left until you see the ball.", ["right", "left"]),  # said outright
])
def test_keep_turning_turns_on_the_way_the_rover_was_turning(text, turns):
    """`Turn right. Keep turning until you see the ball.` was E202 (`until` does not fit): the turn
    kept up had no side, though the sentence before said it."""
    result = compile_ok(text)
    assert [i["movement"]["direction"] for i in result.instructions
            if i["inst_type"] == "run" and i.get("movement", {}).get("direction") in ("left", "right")] == turns
    kept = [i for i in result.instructions if i["inst_type"] == "run" and i["movement"].get("direction") == turns[-1]]
    assert kept[-1]["movement"].get("angle") in (None, 5.0)  # turns on until the ball, or in the steps it said


@pytest.mark.parametrize("text", ["Keep turning until you see the ball.", "Turn around. Keep turning until you see the ball.",
                                  "Move forward 1 foot. Keep turning until you see the ball.",
                                  "Turn the camera left. Keep turning until you see the ball."])  # (a pan: no turn of the car)
def test_keep_turning_with_no_side_before_it_is_refused(text):
    assert not compile_mission(text, "m.txt").ok


@pytest.mark.parametrize("text", ["Turn right. When you see the ball, stop.", "Turn right. Stop when you see the ball.",
                                  "Turn right, and when you see the ball, stop.", "Turn right and stop when you see the ball."])
def test_a_bare_turn_before_a_wait_turns_until_it_ends(text):
    """`Turn right. When you see the ball, stop.` turned 90° and then waited with nothing moving
    (V203), where `turn right and stop when you see the ball` turned until the ball was seen."""
    result = compile_ok(text)
    turn, wait = result.instructions[0], result.instructions[1]
    assert turn["movement"]["direction"] == "right" and turn["movement"].get("angle") is None
    assert wait["inst_type"] == "loop_wait" and compared(wait) == ("ball_seen", "equal", False)
    assert "V203" not in findings(result)


@pytest.mark.parametrize("text", ["Turn left 90 degrees. When you see the ball, stop.", "Turn around. When you see the ball, stop.",
                                  "Turn right. Wait until you see the ball."])
def test_a_turn_with_its_own_end_or_a_plain_wait_is_read_as_said(text):
    result = compile_ok(text)
    assert result.instructions[0]["movement"].get("angle") in (90.0, 180.0)
    assert "V203" in findings(result)  # nothing moves while it waits


FIRST = ["move forward", "back up", "turn right", "veer left", "pan the camera left", "measure the left distance",
         "look left and measure the distance", "get the forward distance", "pan the camera left, get the left distance",
         "set the measurement value to the left distance", "turn left"]
THEN = ["stop when you see the ball", "stop when you hit the wall", "stop when you are 30 inches from the wall",
        "keep going until you hit the wall", "keep turning until you see the ball", "right", "wait until you see the ball",
        "if it is less than 10 inches, stop", "set the measurement value to it", "move forward until it is less than 10 inches",
        "measure the distance", "turn left if you can", "stop if it is more than 40 inches", "measure it",
        "follow the left wall with the measurement value", "if there is no wall, turn left"]


def _graph(text):
    result = compile_mission(text, "m.txt")
    return [{k: v for k, v in i.items() if k != "source"} for i in result.instructions] if result.ok else None


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(FIRST), st.sampled_from(THEN))
def test_what_follows_in_the_next_sentence_reads_as_in_one_sentence(first, then):
    """`A. Then B.` is `A, then B`: whatever B takes from A (the way a drive goes, the side a pan
    faces, what `it` measured, the verb a bare direction repeats) it takes across the full stop too,
    or both are refused. (A drive with its own end is left out: a wait after it has nothing moving.)"""
    assert _graph(f"{first}. Then {then}.") == _graph(f"{first}, then {then}.")


@settings(max_examples=120, deadline=None)
@given(st.sampled_from(["Back up.", "Turn right.", "Turn left 45 degrees.", "Veer right.", "Move forward.", ""]),
       st.sampled_from([("keep turning {d} until you see the ball", ("left", "right")),
                        ("keep turning 5 degrees to the {d} until you see the ball", ("left", "right")),
                        ("keep going {d} until you hit the wall", ("forward", "backward")),
                        ("keep going 2 feet {d}", ("forward", "backward"))]),
       st.booleans())
def test_a_direction_said_outright_is_the_one_kept(before, kept, second):
    """Whatever motion came before, a kept motion that says its way goes that way: the way taken
    from the motion before fills only a gap."""
    form, ways = kept
    way = ways[second]
    result = compile_mission(f"{before} {form.format(d=way)[0].upper()}{form.format(d=way)[1:]}.", "m.txt")
    assert result.ok, [d.message for d in result.diagnostics]
    said = result.instructions[-1] if "feet" in form else next(
        i for i in reversed(result.instructions) if i["inst_type"] == "run" and i["movement"].get("direction") in ways)
    assert said["movement"]["direction"] == way
