"""The simulated rover: the thesis's missions in their worlds, determinism, sensor models against
geometry, nodes with scripted inputs, world-file errors, and `nlgraph run`."""

import dataclasses
import json
import math

import numpy as np
import pytest

from nlgraph.cli import main
from nlgraph.compiler import compile_mission
from nlgraph.diagnostics import CompileError, render as render_diagnostic
from nlgraph.sim.broker import PIVOT_CLEARANCE, MessageBroker, pivot_clearance, swept
from nlgraph.sim.bus import Bus
from nlgraph.sim.camera import render, track_ball
from nlgraph.sim.loop import simulate
from nlgraph.sim.nodes import Movement, Timer
from nlgraph.sim.physics import RAY_FILTER, Physics, RoverSpec
from nlgraph.sim.rays import RayCaster
from nlgraph.sim.sensors import MAX_RANGE, ultrasonic_readings
from nlgraph.sim.world import builtin_worlds, load_world, parse_world

from conftest import ROOT, mission, run

SEEDS = range(10)  # the success matrix (bench/success.py) runs 20 seeds in every world variant


# ---- the thesis's missions
MAZES = ["table_6_5_maze1_path1", "table_6_6_maze1_path2", "table_6_7_maze1_path3",
         "table_6_8_maze2_path1", "table_6_9_maze2_path2"]


# What each mission's text asks for: the follow-the-maze missions, to go on until the camera sees
# the ball; the hand-written paths, to follow the walls into the ball's leg (tables 6.5 and 6.9 with
# the sections the thesis's trees and counts show but its tables leave out, docs/corpus.md), tables
# 6.5 and 6.6 on the thesis's car they were written for; nothing may ever touch a wall.
@pytest.mark.parametrize("name,wanted", [
    ("table_6_5_maze1_path1", {"goal_reached": True}),
    ("table_6_6_maze1_path2", {"goal_reached": True}),
    ("table_6_7_maze1_path3", {"ball_seen_at_end": True, "goal_reached": True}),
    ("table_6_8_maze2_path1", {"ball_seen_at_end": True}),
    ("table_6_9_maze2_path2", {"goal_reached": True})])
def test_maze_missions_do_what_their_text_asks_without_collisions(name, wanted):
    for seed in SEEDS:
        s = run(name, seed, record_trace=False).summary
        assert (s["outcome"], s["collisions"], s["safety_stops"]) == ("completed", 0, 0), (seed, s)
        assert all(s[key] == value for key, value in wanted.items()), (seed, s)


def test_maze2_path1_takes_the_longer_route():
    """To the point where the left-hand rule's run ends, the left-hand rule went round the block and
    the hand-written path 2 did not (thesis §6.7: path 1 "does not take the most efficient path")."""
    long_way = run("table_6_8_maze2_path1", record_trace=False)
    direct = run("table_6_9_maze2_path2", record_trace=False)
    end_x = long_way.summary["final_pose"]["x_in"]
    travelled = 0.0
    for a, b in zip(direct.path, direct.path[1:], strict=False):  # consecutive points
        travelled += ((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5
        if b[0] >= end_x:
            break
    assert long_way.summary["path_length_in"] > 1.5 * travelled


# ---- outcomes that cannot lie: each of these would pass if a summary field were hard-coded
def _world(text: str):
    return parse_world(text, "test.yaml")


ROOM = "name: room\nwalls:\n  - [0, 0, 200, 0]\n  - [200, 0, 200, 200]\n  - [200, 200, 0, 200]\n  - [0, 200, 0, 0]\n"


def test_turning_against_a_side_wall_is_a_collision():
    world = _world(ROOM + "start: {x: 4.5, y: 100, heading: 90}\n")  # 1 in from the west wall
    s = simulate(compile_mission("turn right").instructions, world, record_trace=False).summary
    assert s["outcome"] == "collision" and s["collisions"] >= 1


def test_ending_elsewhere_misses_the_goal_and_the_ball():
    s = simulate(compile_mission("move forward 2 feet").instructions, load_world("maze1"), record_trace=False).summary
    assert s["outcome"] == "completed" and not s["goal_reached"] and not s["ball_reached"]


def test_a_green_ball_is_never_seen():
    world = _world(ROOM + "ball: {x: 100, y: 160, radius: 4, color: green}\nstart: {x: 100, y: 60, heading: 270}\n")
    s = simulate(mission("table_6_4_world1").instructions, world, max_time=40, record_trace=False).summary
    assert s["outcome"] == "timeout" and not s["ball_seen"]


def test_driving_up_to_the_ball_reaches_it():
    world = _world(ROOM + "ball: {x: 100, y: 160, radius: 4, color: orange}\nstart: {x: 100, y: 40, heading: 90}\n")
    text = "move forward until the front distance is less than 20 inches"
    s = simulate(compile_mission(text).instructions, world, record_trace=False).summary
    assert s["outcome"] == "completed" and s["ball_reached"] and s["collisions"] == 0
    turned = simulate(compile_mission(text + "\nturn around").instructions, world, record_trace=False).summary
    assert not turned["ball_reached"]  # near it, but facing away


@pytest.mark.parametrize("seconds, wall_first", [(20, True), (2, False)])
def test_a_time_or_a_condition_ends_the_drive_at_whichever_comes_first(seconds, wall_first):
    """`move forward for N seconds or until C`: near the wall on a long time, at the time far from it."""
    world = _world(ROOM + "start: {x: 100, y: 40, heading: 90}\n")
    text = f"move forward for {seconds} seconds or until the front distance is less than 30 inches\nturn left\n"
    s = simulate(compile_mission(text).instructions, world, record_trace=False).summary
    assert s["outcome"] == "completed" and s["safety_stops"] == 0 and s["collisions"] == 0
    wall_ahead = 200 - s["final_pose"]["y_in"]  # the room's north wall, ahead of the rover
    if wall_first:
        assert 25 < wall_ahead < 40 and s["sim_time_s"] < seconds
    else:
        assert wall_ahead > 60 and seconds < s["sim_time_s"] < seconds + 4  # 2 s, then the 90° turn


def test_waiting_on_a_side_distance_measures_it_as_it_goes():
    """`until the left distance is greater than 50 inches` once waited on the value stored before
    the move, for ever: the rover drove past maze 1's opening into the wall (a safety stop)."""
    text = "pan the camera left\nmove forward until the left distance is greater than 50 inches\nstop\n"
    s = simulate(compile_mission(text).instructions, load_world("maze1"), record_trace=False).summary
    x, y = s["final_pose"]["x_in"], s["final_pose"]["y_in"]
    assert s["outcome"] == "completed" and s["safety_stops"] == 0 and s["collisions"] == 0
    assert 100 < y < 130 and abs(x - 24) < 3  # beside the opening to the first corridor's left


def test_world1_turns_until_the_camera_sees_the_ball():
    for seed in range(5):
        s = run("table_6_4_world1", seed, record_trace=False).summary
        assert s["outcome"] == "completed" and s["ball_seen_at_end"] and s["collisions"] == 0
        ball_bearing = 90.0  # the ball is due north of the start
        assert abs(((s["final_pose"]["heading_deg"] - ball_bearing) + 180) % 360 - 180) <= 35


def test_obstacle_mission_turning_in_place_needs_the_safety_stop():
    """Table 6.3 on the default rover, turning in place: after `turn right` the box's side reads about
    42 in, over the mission's own 40-unit threshold, so its loop never runs and the rover turns back
    toward the box; the safety stop prevents the contact (docs/corpus.md). An honest failure, not a
    collision."""
    for seed in range(3):
        s = run("table_6_3_complex2", seed, record_trace=False, spec=RoverSpec()).summary
        assert (s["outcome"], s["collisions"], s["goal_reached"]) == ("safety_stop", 0, False), s


def test_obstacle_mission_goes_round_the_box_on_the_thesis_car():
    """On the thesis's car (section 5.2), whose turns are arcs, `turn right` carries the rover toward
    the box's side, the 40-unit loops run, and it ends north of the box: the thesis's mission, which
    says so with its `# turning-radius: 10` line."""
    radius = mission("table_6_3_complex2").program.turning_radius
    assert radius == 10.0
    for seed in range(3):
        s = run("table_6_3_complex2", seed, record_trace=False).summary
        assert (s["outcome"], s["collisions"], s["safety_stops"], s["goal_reached"]) == ("completed", 0, 0, True), s


def test_a_car_turn_drives_an_arc_of_its_radius():
    """In place the rover ends where it started; with a 10-in radius a left turn of 90° carries it
    about 10 in ahead (north) and 10 in to the left (west)."""
    instructions = compile_mission("turn left").instructions
    pivot = simulate(instructions, load_world("open"), record_trace=False).summary["final_pose"]
    arc = simulate(instructions, load_world("open"), spec=RoverSpec(turning_radius=10.0),
                   record_trace=False).summary["final_pose"]
    assert math.dist((pivot["x_in"], pivot["y_in"]), (120.0, 100.0)) < 0.5
    assert abs(arc["x_in"] - 110.0) < 2.0 and abs(arc["y_in"] - 110.0) < 2.0, arc
    assert abs(arc["heading_deg"] - 180.0) < 3.0


def test_a_mission_with_no_rover_line_runs_on_the_rover_its_world_was_drawn_for(capsys, tmp_path):
    """Table 6.3 in a user's words has no `# turning-radius:` line; the obstacle world, drawn for
    the thesis's car, turns it in arcs (and says so), its variants too; the mission's own line, the
    option, or a turn the mission says is in place decides first."""
    paraphrase = str(ROOT / "corpus" / "paraphrases" / "missions" / "table_6_3_complex2.2.txt")
    assert main(["run", paraphrase, "--world", "obstacle", "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["outcome"], summary["goal_reached"], summary["collisions"]) == ("completed", True, 0)
    assert (summary["turning_radius_in"], summary["turning_radius_from"]) == (10.0, "world")
    assert main(["run", paraphrase, "--world", "obstacle"]) == 0
    assert "the world's `rover:` line, the rover it was drawn for" in capsys.readouterr().out
    assert main(["run", paraphrase, "--world", "obstacle", "--turning-radius", "0", "--format", "json"]) != 0
    assert json.loads(capsys.readouterr().out)["outcome"] == "safety_stop"  # pivoting, its thresholds do not hold
    narrow = tmp_path / "narrow.yaml"
    assert main(["worlds", "generate", "variant", "obstacle", "--scale", "0.8", "-o", str(narrow)]) == 0
    assert main(["run", paraphrase, "--world", str(narrow), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["turning_radius_in"] == 10.0
    in_place = tmp_path / "in_place.txt"
    in_place.write_text("turn left in place\n")
    assert main(["run", str(in_place), "--world", "obstacle", "--format", "json"]) == 0
    assert "turning_radius_in" not in json.loads(capsys.readouterr().out)
    assert main(["run", paraphrase, "--world", "obstacle", "--ros2"]) == 2
    assert "obstacle: this world is drawn for turns as arcs" in capsys.readouterr().err
    assert main(["run", paraphrase, "--worlds", "obstacle", "open", "--seeds", "0", "--format", "json"]) == 3
    rows = {row["world"]: row for row in json.loads(capsys.readouterr().out)["worlds"]}
    assert rows["obstacle"]["turning_radius_in"] == 10.0 and "turning_radius_in" not in rows["open"]


def test_a_run_held_by_a_remembered_echo_says_so_when_it_times_out(capsys, tmp_path):
    """Table 6.6 turning in place in 36-in corridors pivots half outside the cross corridor; the
    follow's `the forward distance is greater than 20 inches` reads a wall end heard earlier, out
    of the cone now, while the sensor reads 30 in: the timeout said nothing of why it never moved."""
    world = tmp_path / "narrow.yaml"
    assert main(["worlds", "generate", "variant", "maze1", "--scale", "0.75", "--seed", "0", "-o", str(world)]) == 0
    capsys.readouterr()
    mission = str(ROOT / "corpus" / "table_6_6_maze1_path2.txt")
    args = ["run", mission, "--world", str(world), "--turning-radius", "0", "--max-time", "30"]
    assert main([*args, "--format", "json"]) != 0
    summary = json.loads(capsys.readouterr().out)
    echo = summary["echo_read"]
    assert summary["outcome"] == "timeout" and summary["collisions"] == 0
    assert echo["distance_in"] < 20.0 < echo["reading_in"] and echo["t"] > 25.0
    assert summary["still"]["since_s"] < 12.0 and summary["still"]["front_in"] > 20.0  # it never moved on
    assert main(args) != 0
    held = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("held "))
    assert f"the way ahead read {echo['distance_in']:.1f} in" in held and "follow the right wall" in held
    # a run that ends otherwise has nothing to explain
    assert main(["run", mission, "--format", "json"]) == 0
    assert "echo_read" not in json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("text, still", [
    ("wait until the camera sees the orange ball", True),  # nothing moves: stuck from the start
    ("move forward for 3 seconds\nwait until the camera sees the orange ball", True),
    ("while the camera can not see the orange ball, turn left 20 degrees", False),  # busy, not stuck
])
def test_a_timeout_says_where_the_rover_stood_still(text, still, tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text(text + "\n")
    assert main(["run", str(mission), "--world", "open", "--max-time", "20", "--format", "json"]) != 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["outcome"] == "timeout" and ("still" in summary) == still
    if still:
        wait = len(compile_mission(text).instructions) - 1
        assert summary["still"]["inst"] == wait and summary["still"]["since_s"] < 4.0
        assert main(["run", str(mission), "--world", "open", "--max-time", "20"]) != 0
        out = capsys.readouterr().out
        assert f"the rover stood still from {summary['still']['since_s']:.2f} s to the end, at instruction {wait}" in out
        # a mission may only need longer: the way to give it more is said
        assert "timeout   the run ends at 20 s simulated: give --max-time S (up to 86400) to let it run longer" in out


def test_a_mission_runs_on_the_rover_it_was_written_for(capsys):
    """`nlgraph run` drives table 6.3 with arcs, as its `# turning-radius: 10` line says, and says so;
    --turning-radius 0 overrides it (turns in place: the honest safety stop)."""
    path = str(ROOT / "corpus" / "table_6_3_complex2.txt")
    assert main(["run", path, "--format", "json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["outcome"], summary["goal_reached"], summary["turning_radius_in"]) == ("completed", True, 10.0)
    assert main(["run", path]) == 0
    assert "turns     arcs of 10 in radius" in capsys.readouterr().out
    assert main(["run", path, "--turning-radius", "0", "--format", "json"]) != 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["outcome"] == "safety_stop" and "turning_radius_in" not in summary
    assert main(["run", path, "--ros2"]) == 2
    assert "add --turning-radius 0" in capsys.readouterr().err


def test_a_turn_in_place_is_never_driven_as_an_arc(tmp_path, capsys):
    # `in place` is filler to the grammar (every turn pivots), so on an arc car it was dropped
    result = compile_mission("# turning-radius: 10\nturn left in place\n")
    (error,) = result.diagnostics
    assert (error.code, error.span.line, error.span.column) == ("E226", 2, 11)
    path = tmp_path / "m.txt"
    path.write_text("turn left on the spot\n")
    assert main(["run", str(path), "--turning-radius", "10"]) == 2
    assert "says a turn is `in place`" in capsys.readouterr().err
    assert main(["run", str(path), "--world", "open", "--format", "json"]) == 0


def test_a_bad_turning_radius_line_is_a_located_error():
    result = compile_mission("# world: open\n# turning-radius: wide\nturn left\n")
    (error,) = result.diagnostics
    assert (error.code, error.span.line, error.span.column) == ("E004", 2, 19)
    assert "`# turning-radius: 10`" in error.help


def test_the_turning_radius_option(tmp_path, capsys):
    mission_file = tmp_path / "m.txt"
    mission_file.write_text("turn left\n", encoding="utf-8")
    assert main(["run", str(mission_file), "--turning-radius", "10", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["final_pose"]["y_in"] > 105.0
    assert main(["run", str(mission_file), "--turning-radius", "-1"]) == 2
    assert "--turning-radius must be a number of inches from 0" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["table_6_1_basic", "table_6_2_complex1", "table_4_1_avoid"])
def test_other_corpus_missions_complete(name):
    s = run(name, record_trace=False).summary
    assert s["outcome"] == "completed" and s["collisions"] == 0


def test_driving_at_a_wall_stops_before_contact():
    for seed in range(5):
        result = run("section_6_2_collision", seed)
        s = result.summary
        assert s["outcome"] == "safety_stop" and s["collisions"] == 0 and s["safety_stops"] == 1
        assert s["safety_stop"]["inst"] == 0 and s["safety_stop"]["sensor"] == "front"
        assert s["min_clearance_in"] > 0.5
        assert any(r["event"] == "safety_stop" for r in result.trace)


ROOM_WITH_A_BALL = """walls:
  - [0, 0, 240, 0]
  - [240, 0, 240, 240]
  - [240, 240, 0, 240]
  - [0, 240, 0, 0]
ball: {{x: {x}, y: 170, radius: 4}}
start: {{x: 120, y: 20, heading: 90}}
"""


def test_a_ball_just_off_the_path_is_remembered_after_the_cone_loses_it():
    """The ball's edge 0.6 in inside the rover's path: the 15° cone hears it from afar and loses it
    as the rover comes near, so without the memory the rover met it side-on (a collision with no
    safety stop: a generated room of the matrix). It stops on the remembered echo instead."""
    world = parse_world(ROOM_WITH_A_BALL.format(x=126.9), "w.yaml")
    s = simulate(compile_mission("move forward for 30 seconds").instructions, world, record_trace=False).summary
    assert (s["outcome"], s["collisions"]) == ("safety_stop", 0), s
    assert s["safety_stop"].get("remembered") is True, s


def test_a_ball_clear_of_the_path_lets_the_rover_pass():
    world = parse_world(ROOM_WITH_A_BALL.format(x=133.0), "w.yaml")
    s = simulate(compile_mission("move forward for 15 seconds").instructions, world, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["safety_stops"]) == ("completed", 0, 0), s
    assert s["final_pose"]["y_in"] > 180.0  # past the ball


def test_the_echo_memory_knows_the_rovers_and_the_sensors_sizes():
    from nlgraph.sim import echoes
    from nlgraph.sim.sensors import CONE_DEGREES

    assert echoes.HALF_CONE == CONE_DEGREES / 2
    assert echoes.SENSOR_OFFSET == RoverSpec().length / 2
    assert echoes.SWEPT_HALF_WIDTH > RoverSpec().width / 2 + 0.2  # the rover's shell is 0.2 in


def test_an_echo_is_rubbed_out_by_any_ping_that_saw_through_it():
    from nlgraph.sim.echoes import ARC_POINTS, EchoMemory

    memory = EchoMemory()
    memory.hear(0.0, 0.0, 0.0, 34.0, 0.0)  # something 34 in ahead, somewhere in the cone
    assert 33.0 < memory.ahead(0.0, 0.0, 0.0) <= 34.0
    memory.hear(5.0, 0.0, 0.0, 100.0, 5.0)  # nearer now, and nothing within 100 in: it was not there
    assert memory.ahead(5.0, 0.0, 0.0) is None
    before = len(memory.points)  # the first arc's edges (4.4 in off the path): out of the second cone, so still possible
    memory.hear(10.0, 0.0, 0.0, 20.0, 10.0)  # its whole arc lies where the ping before saw nothing
    assert len(memory.points) == before
    memory.hear(10.0, 0.0, 90.0, 20.0, 10.0)  # to the side, where no ping looked: all of its arc is kept
    assert len(memory.points) == before + ARC_POINTS


def test_a_turn_in_place_remembers_one_revolution_of_pings():
    """Table 6.4 in a room where a box hides the ball turns 5° at a time until the timeout, never
    driving: its pings were forgotten only after 40 in of travel, so the memory grew with every
    ping and the run slowed quadratically (451 s simulated took 59 s, 7.6x real time). A turn that
    has come full circle has heard all around again: what it heard before that is forgotten."""
    from nlgraph.sim.echoes import KEEP_TURN, EchoMemory

    memory = EchoMemory()
    for k in range(2000):  # five and a half turns, 1° a ping, a wall 15 in off at every heading
        memory.hear(0.0, 0.0, float(k % 360), 15.0, 0.0)
        if k == 100:
            assert 14.0 < memory.ahead(0.0, 0.0, 100.0) <= 15.0
    assert len(memory.pings) <= KEEP_TURN + 1 and len(memory.points) <= 7 * (KEEP_TURN + 1)
    assert 14.0 < memory.ahead(0.0, 0.0, 1999 % 360) <= 15.0  # what it heard on its last turn is still there


@pytest.mark.parametrize("tilt", [-1.0, 0.0, 1.0])
def test_the_edge_of_a_cone_that_grazed_a_wall_stays_in_the_path_whatever_the_heading_s_noise(tilt):
    """Table 6.6 turning in place in 36-in corridors: the cone grazed the wall running on ahead at
    its edge, 30 in off, 3.9 in beside the path; kept 0.2 in beside the rover's width, that echo
    dropped out of the path when the heading's noise turned it by a degree, and the rover drove
    on into the wall's end beside it. With 0.4 in it holds at any such heading."""
    from nlgraph.sim.echoes import EchoMemory

    memory = EchoMemory()
    memory.hear(0.0, 0.0, 0.0, 30.0, 0.0)
    memory.hear(5.0, 0.0, 0.0, 100.0, 5.0)  # the middle of the arc was not it: only its edges are left
    remembered = memory.ahead(5.0, 0.0, tilt)
    assert remembered is not None and 24.0 < remembered < 25.5


ROOM_WITH_THE_ROVER_BACKED_UP = """walls:
  - [0, 0, 240, 0]
  - [240, 0, 240, 240]
  - [240, 240, 0, 240]
  - [0, 240, 0, 0]
start: {{x: 120, y: {y}, heading: 90}}
"""


@pytest.mark.parametrize("centre, stops", [(9.0, False), (6.6, True)])
def test_a_turn_in_place_stops_only_when_its_corners_would_meet_what_an_end_sensor_hears(centre, stops):
    """The rover's back 3.5 in from a wall's face (its centre 8.5 in; the wall is 1 in thick): its
    corners sweep 6.3 in round the centre, so the turn is safe and must run (it once stopped: the
    margin for braking a drive was asked of a turn, which brings nothing nearer). Its centre 6.1 in
    from the face: the corners would meet it, so the back sensor stops the turn before contact."""
    world = parse_world(ROOM_WITH_THE_ROVER_BACKED_UP.format(y=centre), "w.yaml")
    for seed in range(5):
        s = simulate(compile_mission("turn left 90 degrees").instructions, world, seed=seed, record_trace=False).summary
        assert s["collisions"] == 0, s
        if stops:
            assert (s["outcome"], s["safety_stop"]["sensor"]) == ("safety_stop", "back"), s
        else:
            assert (s["outcome"], s["safety_stops"]) == ("completed", 0), s
            assert abs(s["final_pose"]["heading_deg"] - 180.0) < 3.0, s  # the turn ran to its end


def test_a_short_turn_in_place_asks_only_for_the_room_its_own_sweep_needs():
    """The rover's back 2.0 in from a wall's face: a whole turn's corners would come within 0.7 in
    of it, under the 2.2 in a turn keeps, so a 90-degree turn stops on every seed; 3 degrees swing
    the back's corner under 0.5 in nearer, so that turn runs but for a ping more than 3 sigma short
    (asked the whole sweep, as before, it stopped on 19 of 20 seeds: table 6.9 in 36-in corridors
    stopped 2.3 degrees short of its 90)."""
    world = parse_world(ROOM_WITH_THE_ROVER_BACKED_UP.format(y=7.5), "w.yaml")
    outcomes = {degrees: [simulate(compile_mission(f"turn left {degrees} degrees").instructions, world, seed=seed,
                                   record_trace=False).summary for seed in range(20)] for degrees in (3, 90)}
    assert all(s["collisions"] == 0 for runs in outcomes.values() for s in runs)
    assert all(s["outcome"] == "safety_stop" and s["safety_stop"]["sensor"] == "back" for s in outcomes[90])
    assert sum(s["outcome"] == "completed" for s in outcomes[3]) >= 18


def test_the_sweep_of_a_turn_in_place_covers_only_the_angle_left_to_turn():
    """A thing heard 6.8 in off the rover's centre, 50 degrees to its right, lies outside its body
    now: a turn to the right swings the front right corner over it within 10 degrees, a short turn
    to the left swings the body away from it, and an open-ended turn may sweep anything within the
    corners' reach (6.3 in and the noise)."""
    pose = (0.0, 0.0, 90.0)
    bearing = math.radians(90.0 - 50.0)
    point = (6.8 * math.cos(bearing), 6.8 * math.sin(bearing))
    assert swept(point, pose, -10.0) and not swept(point, pose, 30.0) and swept(point, pose, None)
    assert not swept((0.0, 7.5), pose, None)  # beyond the corners' reach, whatever the turn
    assert pivot_clearance(None) == pivot_clearance(90.0) == PIVOT_CLEARANCE
    assert pivot_clearance(0.0) < pivot_clearance(10.0) < PIVOT_CLEARANCE


def _turns_or_stops(mission: str, world, seeds: int, stop: dict | None) -> None:
    """Every seed: no contact, and a safety stop whose summary has `stop`'s keys, or (None) the
    mission run to its end with no stop."""
    for seed in range(seeds):
        s = simulate(compile_mission(mission).instructions, world, seed=seed, record_trace=False).summary
        assert s["collisions"] == 0, s
        if stop:
            assert s["outcome"] == "safety_stop" and {k: s["safety_stop"][k] for k in stop} == stop, s
        else:
            assert (s["outcome"], s["safety_stops"]) == ("completed", 0), s


def _wall_on_the_left(clearance: float):
    """The room of the backed-up rover, the rover's centre `clearance` in from the face of its west wall."""
    return parse_world(ROOM_WITH_THE_ROVER_BACKED_UP.replace("{{x: 120, y: {y}, heading: 90}}",
                                                             f"{{x: {0.5 + clearance}, y: 120, heading: 90}}"), "w.yaml")


@pytest.mark.parametrize("clearance, stops", [(8.5, False), (6.1, True)])
def test_a_turn_in_place_beside_a_wall_stops_when_the_pan_sensor_hears_it_within_the_corners_sweep(clearance, stops):
    """The same sweep to the side: the rover's centre `clearance` in from the face of a wall on its
    left, the pan head turned to it. At 6.1 in the corners would meet the wall, and only the pan
    sensor hears it (the end sensors look past it), so it stops the turn; at 8.5 in the turn runs."""
    _turns_or_stops("pan the camera left. turn right 90 degrees.", _wall_on_the_left(clearance), 3,
                    {"sensor": "pan"} if stops else None)


@pytest.mark.parametrize("clearance, stops", [(6.1, True), (8.5, False)])
def test_a_turn_in_place_stops_for_a_wall_the_pan_head_heard_before_it_looked_away(clearance, stops):
    """A follow looks to its other side before it turns: the pan head heard the wall on the left,
    6.1 in from the rover's centre, then turned right, and the turn met the wall no sensor faced
    (in a 32-in generated maze). What the head heard at a side, at rest there, holds for a turn in
    place while the rover's centre stays within 2 in of where it heard it."""
    _turns_or_stops("pan the camera left. wait 1 second. pan the camera right. turn right 90 degrees.",
                    _wall_on_the_left(clearance), 3, {"sensor": "pan", "remembered": True} if stops else None)


@pytest.mark.parametrize("beside, stops", [(4.0, True), (8.0, False)])
def test_a_turn_in_place_stops_for_a_box_corner_the_front_cone_heard_on_the_way(beside, stops):
    """A box's corner `beside` in to the left of the rover's path: the front cone hears it from
    35 in off and loses it, the rover drives on past it with 0.3 in to spare, and a turn in place
    there swung a corner into it (a random walk in a generated room). What the cone heard on the
    drive, within the corners' sweep of the rover's centre, stops the turn; 8 in off, it runs."""
    world = parse_world("walls:\n  - [0, 0, 200, 0]\n  - [200, 0, 200, 200]\n  - [200, 200, 0, 200]\n"
                        f"  - [0, 200, 0, 0]\nboxes:\n  - {{x: 60, y: {50 + beside}, width: 30, height: 30}}\n"
                        "start: {x: 20, y: 50, heading: 0}\n", "w.yaml")
    _turns_or_stops("move forward 40 inches. turn left 90 degrees.", world, 3,
                    {"sensor": "front", "remembered": True} if stops else None)


@pytest.mark.parametrize("slant, meets", [(20, 10), (30, 10), (30, 16), (45, 10)])
def test_a_drive_stops_for_a_slanted_wall_the_turn_before_it_swept_its_cone_over(slant, meets):
    """A wall `slant` degrees off the way the rover will drive, coming in from its right, meets the
    line of the rover's right side `meets` in ahead. The cone, narrower than the rover that near,
    hears it only at its edge, ever nearer than the corner is from it, and the corner ran into it
    (random walks in rooms with slanted walls). The turn in place before the drive swept the cone
    over the wall: kept, its echoes stop the drive."""
    a = math.radians(slant)
    x, y = meets, -3.7
    wall = [round(v, 2) for v in (x - 30 * math.cos(a), y - 30 * math.sin(a), x + 60 * math.cos(a), y + 60 * math.sin(a))]
    world = parse_world(f"walls:\n  - {wall}\nstart: {{x: 0, y: 0, heading: -30}}\n", "w.yaml")
    s = simulate(compile_mission("turn left 30 degrees, move forward for 5 seconds").instructions, world,
                 record_trace=False).summary
    assert (s["outcome"], s["collisions"]) == ("safety_stop", 0), s
    assert s["safety_stop"].get("remembered") is True, s


def test_a_large_world_gives_a_run_more_time():
    """A maze of 7 x 6 cells is searched wall by wall: 300 s was too short to reach its far dead end.
    The default time grows with the walls; the thesis's worlds keep about 300 s."""
    from nlgraph.sim.generate import maze, to_world
    from nlgraph.sim.world import time_allowed

    assert time_allowed(load_world("maze1")) == 312 and time_allowed(load_world("open")) == 300
    large = to_world(maze(7, 6, 60.0, 120))
    assert time_allowed(large) == 840
    vast = parse_world("walls:\n  - [0, 0, 90000, 0]\nstart: {x: 10, y: 10, heading: 45}\n", "vast.yaml")
    assert time_allowed(vast) == 3600  # at most an hour unless told
    s = simulate(compile_mission("while the camera can not see the ball, follow the maze").instructions, large,
                 record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s
    assert s["sim_time_s"] > 300


def test_reversing_uses_the_back_sensor():
    compiled = compile_mission("move backward for 30 seconds")
    s = simulate(compiled.instructions, load_world("open"), record_trace=False).summary
    assert s["outcome"] == "safety_stop" and s["safety_stop"]["sensor"] == "back" and s["collisions"] == 0


def test_turns_are_measured_by_the_imu():
    compiled = compile_mission("turn left\nturn right 45 degrees")
    s = simulate(compiled.instructions, load_world("open"), record_trace=False).summary
    assert abs(s["final_pose"]["heading_deg"] - 135.0) < 3.0


def test_timed_move_covers_speed_times_time():
    compiled = compile_mission("set the speed of the car to 50\nmove forward for 2 seconds")
    s = simulate(compiled.instructions, load_world("open"), record_trace=False).summary
    assert 20.0 < s["final_pose"]["y_in"] - 100.0 < 26.0  # 12 in/s for 2 s, less the acceleration


def test_distance_moves_are_counted_by_wheels_that_are_off_by_a_few_percent():
    """`move forward 40 inches` ends where the encoders say 40: not exactly 40, different per
    seed, the same for the same seed."""
    compiled = compile_mission("move forward 40 inches")
    ends = [simulate(compiled.instructions, load_world("open"), seed=seed, record_trace=False).summary["final_pose"]["y_in"]
            for seed in (0, 1, 2, 3, 0)]
    travelled = [y - 100.0 for y in ends]
    assert all(34.0 < t < 46.0 for t in travelled), travelled
    assert len({round(t, 2) for t in travelled[:4]}) == 4 and travelled[0] == travelled[4]


def test_timeout():
    compiled = compile_mission("while the camera can not see the ball, turn left 5 degrees")
    s = simulate(compiled.instructions, load_world("open"), max_time=5, record_trace=False).summary
    assert s["outcome"] == "timeout" and s["sim_time_s"] == pytest.approx(5.0)


# ---- determinism
def test_same_seed_same_trace_and_summary():
    a, b = run("table_6_7_maze1_path3", 3), run("table_6_7_maze1_path3", 3)
    assert a.trace == b.trace and a.summary == b.summary
    c = run("table_6_7_maze1_path3", 4)
    assert c.trace != a.trace


def test_camera_culling_changes_nothing():
    a = run("table_6_4_world1", 1, cull_camera=True)
    b = run("table_6_4_world1", 1, cull_camera=False)
    assert a.summary == b.summary and a.trace == b.trace


# ---- sensors and camera against geometry
WALL_WORLD = """
walls:
  - [100, -50, 100, 50]
start: {x: 0, y: 0, heading: 0}
"""


def read(caster, x, y, angle, rng):
    return ultrasonic_readings(caster, [(x, y, angle)], [rng])[0]


def test_ultrasonic_reads_the_distance_to_a_wall():
    caster = RayCaster(parse_world(WALL_WORLD, "w.yaml"))
    rng = np.random.default_rng(0)
    readings = [read(caster, 10.0, 0.0, 0.0, rng) for _ in range(200)]
    assert abs(np.mean(readings) - 89.5) < 0.1 and 0.1 < np.std(readings) < 0.6  # wall face at x = 99.5
    assert read(caster, 10.0, 0.0, math.pi, rng) == MAX_RANGE  # nothing behind


def test_ultrasonic_cone_sees_off_axis():
    caster = RayCaster(parse_world("walls:\n  - [50, 5, 50, 20]\nstart: {x: 0, y: 0}\n", "w.yaml"))
    assert read(caster, 0.0, 0.0, 0.0, np.random.default_rng(0)) < 60  # 5.7° off the axis, inside the 15° cone
    assert read(caster, 0.0, 0.0, math.radians(-20), np.random.default_rng(0)) == MAX_RANGE


def test_ray_caster_agrees_with_pymunk():
    world = load_world("maze2")
    physics, caster = Physics(world, RoverSpec()), RayCaster(world)
    angles = np.radians(np.arange(0, 360, 7.5))
    ours, _ = caster.cast(120.0, 24.0, angles, 400.0)
    for angle, distance in zip(angles, ours, strict=True):
        end = (120 + 400 * math.cos(angle), 24 + 400 * math.sin(angle))
        hit = physics.space.segment_query_first((120.0, 24.0), end, 0, RAY_FILTER)
        assert abs(distance - hit.alpha * 400) < 0.6  # square wall ends vs pymunk's round ones


def test_camera_sees_the_ball_and_not_through_walls():
    world = load_world("world1")
    caster = RayCaster(world)
    seen, cx, _ = track_ball(render(caster, world.ball, 100, 60, math.radians(90)))
    assert seen and abs(cx - 80) < 5
    seen, cx, _ = track_ball(render(caster, world.ball, 100, 60, math.radians(110)))
    assert seen and cx > 110  # the view turned 20° left, so the ball appears right of centre
    assert not track_ball(render(caster, world.ball, 100, 60, math.radians(270)))[0]
    blocked = parse_world("walls:\n  - [-20, 30, 20, 30]\nball: {x: 0, y: 60, radius: 4}\nstart: {x: 0, y: 0}\n", "w.yaml")
    assert not track_ball(render(RayCaster(blocked), blocked.ball, 0, 0, math.radians(90)))[0]


# ---- nodes with scripted inputs
class FakeDrive:
    def __init__(self):
        self.heading, self.speed, self.commands = 0.0, 0.0, []

    def imu(self):
        return {"heading": self.heading, "yaw_rate": 0.0}

    def command(self, speed, rate):
        self.commands.append((speed, rate))

    def forward_velocity(self):
        return self.speed

    def odometry(self, dt):
        return abs(self.speed) * dt


def test_movement_turn_finishes_on_the_imu_angle():
    bus = Bus()
    drive = FakeDrive()
    node = Movement(bus.port("movement"), drive, RoverSpec())
    done = []
    bus.port("test").subscribe("sensors", done.append)
    bus.port("test").publish("movement", {"inst_count": 4, "direction": "left", "angle": 90.0})
    bus.spin()
    for _ in range(100):
        node.update(0.01)
        bus.spin()
        if done:
            break
        drive.heading += 1.0  # the IMU reports a degree per step
    assert done == [{"sensor": "movement", "inst_count": 4, "achieved": True}]
    assert 85 <= drive.heading <= 90


def test_timer_reports_with_its_instruction():
    bus = Bus()
    timer = Timer(bus.port("timer"))
    got = []
    bus.port("test").subscribe("sensors", got.append)
    bus.port("test").publish("timer", {"inst_count": 2, "time": 0.5})
    bus.spin()
    timer.update(0.49)
    assert got == []
    timer.update(0.5)
    bus.spin()
    assert got == [{"sensor": "timer", "inst_count": 2, "achieved": True}]


def test_a_pan_that_moved_reports_done_once_the_camera_has_seen_where_it_faces():
    """The ball check after `pan the camera left` once tested the frame taken on the way: a
    right-hand follower 10 in from the ball read no ball, turned round and met it."""
    from types import SimpleNamespace

    from nlgraph.sim.nodes import PAN_SETTLE, Pan

    bus = Bus()
    head = SimpleNamespace(angle=0.0, tilt=0.0)
    pan = Pan(bus.port("pan"), head)
    got = []
    bus.port("test").subscribe("sensors", got.append)

    def ticks_until_done(direction):
        bus.port("test").publish("pan", {"direction": direction, "inst_count": 3})
        bus.spin()
        got.clear()
        for tick in range(200):
            pan.update(0.01)
            bus.spin()
            if got:
                return tick + 1
        raise AssertionError("the pan never reported")

    moving = ticks_until_done("left")  # 90° at 180°/s, then the settle
    assert head.angle == 90.0 and moving * 0.01 >= 0.5 + PAN_SETTLE - 0.01
    assert got == [{"sensor": "pan", "inst_count": 3, "achieved": True}]
    assert ticks_until_done("left") == 1  # already facing left: nothing to settle


def test_a_right_hand_follower_sees_the_ball_it_stops_beside():
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(5, 5, 60.0, 2017))  # the matrix's askew column, k = 17
    world = dataclasses.replace(world, start=dataclasses.replace(world.start, heading=world.start.heading - 15.0))
    text = "until the camera sees the orange ball, follow the right wall\nstop\n"
    s = simulate(compile_mission(text).instructions, world, seed=17, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_broker_loop_wait_blocks_until_the_sensor_says_so():
    instructions = compile_mission("move forward\nwhen the car is 30 inches from the wall, stop").instructions
    bus = Bus()
    port = bus.port("test")
    port.advertise("get_movement_data", lambda r: {"direction": None, "speed": 0.0, "speed_setting": 50})
    sent = []
    port.subscribe("instruction", sent.append)
    broker = MessageBroker(bus.port("message_broker"), instructions, 40.0)
    port.publish("sensors", {"sensor": "ultrasonic", "front": 80.0, "back": 100.0})
    bus.spin()
    broker.tick(0.0)
    bus.spin()
    assert broker.pc == 1 and len(sent) == 1  # moving, waiting
    broker.tick(0.1)
    assert broker.pc == 1
    port.publish("sensors", {"sensor": "ultrasonic", "front": 29.0, "back": 100.0})
    bus.spin()
    broker.tick(0.2)
    bus.spin()
    assert broker.pc == 2 and sent[-1]["movement"] == {"direction": "stop"}
    port.publish("sensors", {"sensor": "movement", "inst_count": 2, "achieved": True})
    bus.spin()
    broker.tick(0.3)
    assert broker.outcome == "completed"


# ---- worlds
def test_builtin_worlds():
    assert builtin_worlds() == ["maze1", "maze1_end", "maze2", "obstacle", "open", "world1"]
    for name in builtin_worlds():
        world = load_world(name)
        assert world.description and world.walls


@pytest.mark.parametrize("text,line,words", [
    ("walls:\n  - [0, 0, 10, 0]\n", 1, "needs a `start"),
    ("walls:\n  - [0, 0, 10]\nstart: {x: 0, y: 0}\n", 2, "[x1, y1, x2, y2]"),  # the wall's own line
    ("walls:\n  - [0, 0, 10, 0]\nstart:\n  x: 0\n  y: north\n", 5, "`y` must be a finite number"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nball: {x: 1, y: 2, color: plaid}\n", 4, "unknown ball colour"),
    ("walls: [[0, 0, 10, 0]\nstart: {x: 0, y: 0}\n", 2, "not a world file nlgraph can read"),
    ("name: w\nwalls: 5\nstart: {x: 0, y: 0}\n", 2, "`walls` must be a list"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nball: {x: 1, y: 2, color: [1, 2]}\n", 4, "unknown ball colour"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nwall_thickness: thick\n", 4, "`wall_thickness` must be a finite number"),
    # a key the file does not know was dropped: the world had no ball, the rover faced north
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nbal: {x: 1, y: 2}\n", 4, "unknown key 'bal' in a world file: "
     "did you mean `ball`?"),
    ("walls:\n  - [0, 0, 10, 0]\nstart:\n  x: 0\n  y: 0\n  headng: 45\n", 6, "'headng' in the start: did you mean `heading`?"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nboxes:\n  - {x: 1, y: 2, width: 3, hieght: 4}\n", 5,
     "'hieght' in a box"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nrover: {turning_radius: -3}\n", 4, "`turning_radius` must be"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nrover:\n  turning_raduis: 10\n", 5, "in the rover: did you mean"),
    ("walls:\n  - [0, 0, 10, 0]\nstart: {x: 0, y: 0}\nrover: car\n", 4, "`rover` is `{turning_radius: N}`"),
])
def test_world_errors_name_the_file_and_line(text, line, words):
    with pytest.raises(CompileError) as error:
        parse_world(text, "my_world.yaml")
    d = error.value.diagnostics[0]
    assert d.file == "my_world.yaml" and words in d.message and d.span.line == line and d.help
    assert render_diagnostic(d, None).startswith(f"my_world.yaml:{line}:1: error[E010]: ")


def test_a_users_world_file_works_by_path(tmp_path, capsys):
    world = tmp_path / "hall.yaml"
    world.write_text("name: hall\nwalls:\n  - [0, 0, 0, 500]\n  - [48, 0, 48, 500]\nstart: {x: 24, y: 10, heading: 90}\n"
                     "goal: {x_min: 0, y_min: 30, x_max: 48, y_max: 500}\n")
    mission = tmp_path / "m.txt"
    mission.write_text("move forward for 2 seconds\n")
    assert main(["run", str(mission), "--world", str(world), "--format", "json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["world"] == "hall" and s["goal_reached"]


def test_unknown_world_is_reported(capsys, tmp_path):
    mission = tmp_path / "m.txt"
    mission.write_text("turn left\n")
    assert main(["run", str(mission), "--world", "atlantis"]) == 1
    assert "no world named `atlantis`" in capsys.readouterr().err


# ---- nlgraph run
def test_run_json_has_the_documented_keys(tmp_path, capsys):
    trace, plot = tmp_path / "t.jsonl", tmp_path / "p.png"
    code = main(["run", str(ROOT / "corpus" / "table_6_4_world1.txt"), "--format", "json", "--seed", "2",
                 "--trace", str(trace), "--plot", str(plot)])
    s = json.loads(capsys.readouterr().out)
    assert code == 0
    for key in ("outcome", "world", "seed", "sim_time_s", "wall_time_s", "real_time_factor", "instructions_executed",
                "collisions", "min_clearance_in", "safety_stops", "ball_seen", "ball_seen_at_end", "goal_reached",
                "final_pose", "path_length_in"):
        assert key in s
    assert set(s["final_pose"]) == {"x_in", "y_in", "heading_deg"} and s["seed"] == 2
    events = {json.loads(line)["event"] for line in trace.read_text().splitlines()}
    assert {"instruction_start", "instruction_end", "sensors", "pose"} <= events
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_without_a_file_runs_a_thesis_maze(capsys):
    assert main(["run", "--format", "json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["world"] == "maze1" and s["outcome"] == "completed" and s["goal_reached"]


def test_run_refuses_a_mission_with_errors(capsys, tmp_path):
    mission = tmp_path / "m.txt"
    mission.write_text("otherwise, stop\n")
    assert main(["run", str(mission)]) == 1
    assert "E210" in capsys.readouterr().err


def test_run_text_summary_names_the_sentence_of_a_safety_stop(capsys):
    assert main(["run", str(ROOT / "corpus" / "section_6_2_collision.txt")]) == 3
    out = capsys.readouterr().out
    assert "safety_stop" in out and "'the car should move forward for 30 seconds'" in out


from hypothesis import given, settings, strategies as st  # noqa: E402

yaml_values = st.recursive(st.none() | st.booleans() | st.integers(-5, 300) | st.floats(allow_nan=False) |
                           st.sampled_from(["orange", "x", "north"]),
                           lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
                               st.sampled_from(["x", "y", "heading", "radius", "color", "width", "height",
                                                "x_min", "y_min", "x_max", "y_max"]), inner, max_size=5),
                           max_leaves=15)


@settings(max_examples=300, deadline=None)
@given(st.dictionaries(st.sampled_from(["name", "walls", "boxes", "ball", "start", "goal", "wall_thickness",
                                        "description"]), yaml_values, max_size=7))
def test_any_world_file_loads_or_reports(data):
    import yaml

    try:
        parse_world(yaml.safe_dump(data), "w.yaml")
    except CompileError as error:
        assert error.diagnostics[0].file == "w.yaml"
