"""Worlds nobody shaped for the missions: generated mazes, narrower and wider corridors, a rover
set down askew, balls where no camera was meant to find them (the full matrix: python
bench/success.py; here its fast seeded subset)."""

import dataclasses
import json
import math

import pytest

from nlgraph.cli import main
from nlgraph.compiler import compile_mission
from nlgraph.sim.broker import MessageBroker
from nlgraph.sim.bus import Bus
from nlgraph.sim.loop import simulate
from nlgraph.sim.world import load_world

from conftest import ROOT, mission, run


# ---- worlds nobody shaped for the missions (the full matrix: python bench/success.py)
# the 36-in mazes are ones where the rover once turned at an opening's near edge (a collision, a
# cycle that never ended); the 60-in one had the ball on the right at a dead end
@pytest.mark.parametrize("width,maze_seed,seed", [(36.0, 3, 0), (36.0, 6, 0), (48.0, 2, 2), (60.0, 2, 0)])
def test_follow_the_maze_finds_the_ball_in_generated_mazes(width, maze_seed, seed):
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(5, 5, width, maze_seed))
    s = simulate(mission("table_6_7_maze1_path3").instructions, world, seed=seed, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s
    assert s["min_clearance_in"] > 5.0, s  # it turned in the opening's middle, not at its edge


def test_table_6_7_finds_the_ball_in_a_maze_of_several_widths():
    """Corridors of 36 to 60 in in one maze: the left distance 6.7 measures at its start (29 in, a
    58-in corridor) is not held in a 36-in one (it drove 7 in from the far wall, read that wall as
    blocking the way and stopped, the turn around too near it)."""
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(5, 5, 36.0, 3007, widest=60.0))
    s = simulate(mission("table_6_7_maze1_path3").instructions, world, seed=7, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["safety_stops"], s["ball_seen_at_end"]) == ("completed", 0, 0, True), s


# a maze of several widths with the start beside an opening on the left (Kruskal's, not the depth-first
# generator's, whose start is in a corner): turned 8 in from the opening's far side into a 45-in corridor,
# the rover read its new left wall 36 in away, drove the corridor's length without holding it and met a
# dead end too near the far wall to turn around
SIDE_OPENING_AT_THE_START = {
    "name": "k7010", "wall_thickness": 2.0,
    "walls": [[0.0, 0.0, 243.1, 0.0], [58.7, 58.9, 96.9, 58.9], [0.0, 97.5, 58.7, 97.5], [96.9, 97.5, 199.6, 97.5],
              [58.7, 142.7, 199.6, 142.7], [0.0, 194.2, 243.1, 194.2], [0.0, 0.0, 0.0, 194.2],
              [96.9, 58.9, 96.9, 142.7], [155.8, 0.0, 155.8, 58.9], [155.8, 142.7, 155.8, 194.2],
              [199.6, 58.9, 199.6, 97.5], [243.1, 0.0, 243.1, 194.2]],
    "ball": {"x": 126.3, "y": 168.5, "radius": 4, "color": "orange"},
    "start": {"x": 221.3, "y": 120.1, "heading": 90.0},
}


def test_follow_the_maze_holds_a_corridor_it_turned_into_off_its_middle():
    from nlgraph.sim.generate import to_world

    program = compile_mission("while the camera can not see the orange ball, follow the maze\nstop\n").instructions
    s = simulate(program, to_world(SIDE_OPENING_AT_THE_START), seed=10, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["safety_stops"], s["ball_seen_at_end"]) == ("completed", 0, 0, True), s


# 36-in mazes (maze seed 3000 + k, set down as the matrix's askew column turns seed k) where the
# rover, its held heading not yet turned to the walls (measured over 36 in of wall, longer than a
# cell's wall beside the start), looked into an opening at a slant, read a wall and shuttled between
# that false dead end and the start until the timeout
@pytest.mark.parametrize("text,k", [("while the camera can not see the orange ball, follow the maze", 4),
                                    ("while the camera can not see the orange ball, follow the maze", 5),
                                    ("until the camera sees the orange ball, follow the right wall", 7)])
def test_a_rover_set_down_askew_in_narrow_corridors_finds_the_ball(text, k):
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(5, 5, 36.0, 3000 + k))
    turn = (5.0 + 5.0 * (k % 3)) * (1.0 if k % 2 == 0 else -1.0)  # bench/success.py's askew(k)
    world = dataclasses.replace(world, start=dataclasses.replace(world.start, heading=world.start.heading + turn))
    s = simulate(compile_mission(text + "\nstop").instructions, world, seed=k, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


# 54-in mazes with the ball in the middle of a dead end the rover drives straight into: holding the
# default 20 in from its left wall, the rover's path runs 7 in beside the corridor's middle, into
# the ball's side; veering toward the wall turns the front cone 8° away from it, so the cone lost the
# ball at 32 in, `the forward distance is greater than 20 inches` then read the end wall behind it,
# and only the safety stop kept the rover off the ball (6 of 48 generated mazes of 54 and 58 in)
@pytest.mark.parametrize("size,maze_seed", [((5, 7), 202), ((6, 6), 202)])
def test_a_ball_the_front_cone_lost_still_blocks_the_way_ahead(size, maze_seed):
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(*size, 54.0, maze_seed))
    text = "while the camera can not see the orange ball, follow the maze\nstop\n"
    s = simulate(compile_mission(text).instructions, world, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["safety_stops"], s["ball_seen_at_end"]) == ("completed", 0, 0, True), s


def test_the_broker_reads_the_way_ahead_as_the_nearest_thing_in_it():
    """A condition on the forward distance reads a remembered echo in the rover's way when the
    reading has lost it (by more than the noise), and the reading itself otherwise."""
    bus = Bus()
    port = bus.port("test")
    motion = {"direction": "forward", "speed": 0.0, "pose": (0.0, 0.0, 0.0), "odometer": 0.0}
    port.advertise("get_movement_data", lambda r: motion)
    broker = MessageBroker(bus.port("message_broker"), [], 40.0)
    port.publish("sensors", {"sensor": "ultrasonic", "front": 30.0, "back": 100.0})  # the ball, 35 in from the centre
    bus.spin()
    motion.update(pose=(10.0, 0.0, 8.0), odometer=10.0)  # a veer turned the cone 8° off it
    port.publish("sensors", {"sensor": "ultrasonic", "front": 60.0, "back": 100.0})  # the wall behind it
    bus.spin()
    assert broker.live["forward_distance"] == 60.0
    assert broker.value("forward_distance") == pytest.approx(19.7, abs=0.3)
    motion.update(direction=None, speed=0.0)  # a stop turns nothing: the ball is still in the way
    port.publish("sensors", {"sensor": "ultrasonic", "front": 60.0, "back": 100.0})
    bus.spin()
    assert broker.value("forward_distance") == pytest.approx(19.7, abs=0.3)
    motion.update(direction="turning", pose=(10.0, 0.0, 14.0))  # a turn away from it keeps it
    port.publish("sensors", {"sensor": "ultrasonic", "front": 60.0, "back": 100.0})
    bus.spin()
    motion.update(direction=None, pose=(10.0, 0.0, 8.0))
    port.publish("sensors", {"sensor": "ultrasonic", "front": 60.0, "back": 100.0})
    bus.spin()
    assert broker.value("forward_distance") == pytest.approx(19.7, abs=0.3)
    for heading in (8.0, 0.0, -8.0):  # a turn whose cone sweeps over it and hears farther rubs it out
        motion.update(direction="turning", pose=(10.0, 0.0, heading))
        port.publish("sensors", {"sensor": "ultrasonic", "front": 60.0, "back": 100.0})
        bus.spin()
    assert broker.value("forward_distance") == 60.0


def test_a_box_corner_beside_the_path_is_remembered_between_short_steps():
    """A random walk in 6-in steps heads south past a box whose corner juts 0.3 in into the rover's
    path: the cone, narrower than the rover, loses the corner 26 in off and then hears the box's
    side, along the path, at 25 in, so `if the forward distance is less than 25 inches` read 25.x
    on every step. The echo memory kept the corner while the rover drove, but forgot it at each
    stop between steps, and the rover drove into it; kept through a stop, the test reads it."""
    from nlgraph.sim.generate import room, to_world

    text = ("until the camera sees the orange ball, if the forward distance is less than 25 inches, turn right. "
            "otherwise, move forward 6 inches\nstop\n")
    s = simulate(compile_mission(text).instructions, to_world(room(240.0, 240.0, 4, 3)), seed=3,
                 record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_follow_the_maze_sees_a_ball_at_the_end_of_the_last_leg():
    """Blocked at the end of the second leg, the rover looks right, up the last leg, and sees the
    ball at its far end: what the mission's text asks for."""
    for seed in range(3):
        s = simulate(mission("table_6_7_maze1_path3").instructions, load_world("maze1_end"), seed=seed,
                     record_trace=False).summary
        assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


@pytest.mark.parametrize(("speed", "world"), [(25, "maze1"), (20, "maze2"), (25, (48.0, 1002))])
def test_follow_the_maze_finds_the_ball_slowly_too(speed, world):
    """A slow rover's stop carries it on less: it stopped where the new corridor's wall was first
    heard, the sonar cone straddling the wall's end, read an opening there at rest and turned into
    the wall (14 of 30 runs at speed 20 or 25 timed out, circling). It now drives 6 in on."""
    from nlgraph.sim.generate import maze, to_world

    text = (f"set the speed to {speed}\npan the camera left\nget the left distance\nset the measurement value to "
            "the left distance\nwhile the camera can not see the orange ball, follow the maze\nstop\n")
    place = load_world(world) if isinstance(world, str) else to_world(maze(5, 5, *world))
    s = simulate(compile_mission(text).instructions, place, seed=0, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_follow_the_maze_alone_sets_up_what_it_needs():
    """No pan, no measurement first: the macro faces its pan head and uses the default setpoint."""
    instructions = compile_mission("while the camera can not see the orange ball, follow the maze").instructions
    s = simulate(instructions, load_world("maze1"), record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True)


def test_follow_the_maze_looks_right_for_the_ball_at_a_dead_end():
    """Holding the default 20 in from the left wall of a 60-in maze, the rover passes the ball in the
    middle of its dead end; it sees it when it looks right there, instead of turning round into it."""
    from nlgraph.sim.generate import maze, to_world

    instructions = compile_mission("while the camera can not see the orange ball, follow the maze").instructions
    s = simulate(instructions, to_world(maze(5, 5, 60.0, 2)), record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["safety_stops"], s["ball_seen_at_end"]) == ("completed", 0, 0, True), s


# the wall followers once stopped at the first corner for ever; with a hand on the wall they find the
# ball in the narrowest and the widest corridors the issue names (mazes of bench/success.py)
@pytest.mark.parametrize("text,width,maze_seed", [
    ("follow the left wall until the camera sees the orange ball", 36.0, 1006),
    ("follow the left wall until the camera sees the orange ball", 36.0, 1011),
    ("until the camera sees the orange ball, follow the right wall", 36.0, 1004),
    ("until the camera sees the orange ball, follow the right wall", 60.0, 1001),
])
def test_following_a_wall_until_the_ball_is_seen_finds_it_in_generated_mazes(text, width, maze_seed):
    from nlgraph.sim.generate import maze, to_world

    s = simulate(compile_mission(text + "\nstop").instructions, to_world(maze(5, 5, width, maze_seed)),
                 record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_a_wall_follow_that_a_distance_ends_is_the_plain_step():
    """The thesis's `while the right distance is less than 50 inches, follow the right wall` must stop
    following where the wall ends, not turn into the opening itself; repeated until the ball is
    seen, the same words turn at corners and openings."""
    loop = compile_mission("while the right distance is less than 50 inches, follow the right wall").instructions
    until = compile_mission("until the camera sees the orange ball, follow the right wall").instructions
    assert not any(i.get("movement", {}).get("direction") in ("left", "right", "around") for i in loop)
    assert {"right", "around"} <= {i.get("movement", {}).get("direction") for i in until}


def test_a_contact_after_a_safety_stop_is_a_collision(monkeypatch):
    import nlgraph.sim.broker as broker

    monkeypatch.setattr(broker, "SAFETY_MARGIN", -1.5)  # a stop that comes too late to prevent the contact
    s = simulate(compile_mission("move forward for 30 seconds").instructions, load_world("open"),
                 record_trace=False).summary
    assert s["safety_stops"] == 1 and s["collisions"] >= 1 and s["outcome"] == "collision"


@pytest.mark.parametrize("scale", [0.75, 1.25])
def test_follow_the_maze_in_maze1_with_other_corridors(scale):
    from nlgraph.sim.generate import to_world, variant

    world = to_world(variant(load_world("maze1"), scale, 2.0, seed=5))
    s = simulate(mission("table_6_7_maze1_path3").instructions, world, seed=5, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"], s["goal_reached"]) == ("completed", 0, True, True), s


@pytest.mark.parametrize("name", ["table_6_5_maze1_path1", "table_6_6_maze1_path2"])
def test_the_hand_written_paths_fit_corridors_a_quarter_narrower_on_their_car(name):
    """Maze 1 with 36-in corridors: the 30-in stop at the first leg's end leaves the rover near the
    cross corridor's edge; the car's arc carries it into the corridor (its `# turning-radius: 10`),
    where a pivot left table 6.6 beside a wall end no sensor faced (6 collisions in 20 seeds)."""
    from nlgraph.sim.generate import to_world, variant

    world = to_world(variant(load_world("maze1"), 0.75, 0.0, seed=0))
    for seed in (1, 2):
        s = run(name, seed, world, record_trace=False).summary
        assert (s["outcome"], s["collisions"], s["goal_reached"]) == ("completed", 0, True), (seed, s)


def test_a_setpoint_measured_up_an_open_corridor_is_not_held():
    """Table 6.7 in a generated maze with the rover set down facing the start cell's wall, its only
    opening on the left: `get the left distance` then reads up the open corridor (over 100 in), a
    setpoint no corridor lets it hold. Held as written, the rover veered toward the far wall (9 of 9
    runs of 36-60-in mazes failed, 6 with a collision); over 44 in it is an opening's reading, and the step holds
    the default 20 in instead."""
    from nlgraph.sim.generate import maze, to_world

    data = maze(5, 5, 48.0, 0)
    data["start"]["heading"] = (data["start"]["heading"] + 270.0) % 360.0
    s = simulate(mission("table_6_7_maze1_path3").instructions, to_world(data), seed=0, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_generated_mazes_are_perfect_and_seeded():
    from nlgraph.sim.generate import maze

    a, b = maze(6, 4, 48.0, 7), maze(6, 4, 48.0, 7)
    assert a == b and a != maze(6, 4, 48.0, 8)
    cells = 6 * 4
    # a perfect maze has cells - 1 passages: the internal wall length left is the grid's less them
    internal = sum(abs(w[2] - w[0]) + abs(w[3] - w[1]) for w in a["walls"]) - 2 * (6 + 4) * 48.0
    grid = ((6 - 1) * 4 + (4 - 1) * 6) * 48.0
    assert internal == pytest.approx(grid - (cells - 1) * 48.0)
    goal, ball = a["goal"], a["ball"]
    assert goal["x_min"] < ball["x"] < goal["x_max"] and goal["y_min"] < ball["y"] < goal["y_max"]


def test_worlds_generate_writes_a_world_that_runs(tmp_path, capsys):
    out = tmp_path / "m.yaml"
    assert main(["worlds", "generate", "maze", "--size", "3x3", "--corridor", "48", "--seed", "4", "-o", str(out)]) == 0
    world = load_world(str(out))
    assert world.ball is not None and world.goal is not None and len(world.walls) >= 4
    assert main(["worlds", "generate", "maze", "--size", "3x", "-o", str(out)]) == 2
    assert "--size must look like" in capsys.readouterr().err


def test_a_maze_of_several_widths_is_the_same_maze_with_its_cells_resized(tmp_path, capsys):
    """`--corridor 36-60`: each column and row of cells its own width in the range; the passages
    are the seed's (the walls of the one-width maze, each moved with its cell's edges)."""
    from nlgraph.sim.generate import maze, to_world

    out = tmp_path / "m.yaml"
    assert main(["worlds", "generate", "maze", "--corridor", "36-60", "--seed", "5", "-o", str(out)]) == 0
    mixed, plain = maze(5, 5, 36.0, 5, widest=60.0), maze(5, 5, 36.0, 5)
    assert load_world(str(out)).walls == to_world(mixed).walls
    width = max(max(w[0], w[2]) for w in mixed["walls"])  # the outer walls: the cells' widths summed
    height = max(max(w[1], w[3]) for w in mixed["walls"])
    assert 5 * 36.0 < width < 5 * 60.0 and 5 * 36.0 < height < 5 * 60.0 and width != height
    assert len(mixed["walls"]) == len(plain["walls"])
    for written, said in (("60-36", "narrowest width first"), ("36-300", "from 24 to 240"), ("wide", "a range")):
        assert main(["worlds", "generate", "maze", "--corridor", written, "-o", str(out)]) == 2
        assert said in capsys.readouterr().err


def test_many_runs_at_once(tmp_path, capsys):
    mission = tmp_path / "m.txt"
    mission.write_text("move forward for 1 second\n")
    assert main(["run", str(mission), "--seeds", "0-2", "--worlds", "open", "world1", "--jobs", "2",
                 "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["runs"] == 6 and report["all_completed"]
    assert [(w["world"], w["runs"], w["outcomes"]) for w in report["worlds"]] == [
        ("open", 3, {"completed": 3}), ("world1", 3, {"completed": 3})]
    wall = tmp_path / "wall.txt"
    wall.write_text("move forward for 30 seconds\n")
    assert main(["run", str(wall), "--seeds", "0-1", "--worlds", "open"]) == 3  # safety stops are failures
    assert "not completed: seeds 0, 1" in capsys.readouterr().out
    assert main(["run", str(wall), "--seeds", "9-1"]) == 2


def test_the_ray_index_changes_no_reading(monkeypatch):
    """Choosing the edges near the rays (worlds of many walls) gives exactly what testing every
    edge gives."""
    import numpy as np

    import nlgraph.sim.rays as rays
    from nlgraph.sim.generate import maze, to_world

    world = to_world(maze(12, 12, 48.0, 3))
    caster = rays.RayCaster(world)
    rng = np.random.default_rng(0)
    xs, ys = rng.uniform(0, 12 * 48, 200), rng.uniform(0, 12 * 48, 200)
    angles = rng.uniform(-np.pi, np.pi, 200)
    def cone(k):  # a sonar-like bundle of five rays from one point: its box holds a few edges only
        return caster.cast(xs[k], ys[k], angles[k] + np.radians(np.linspace(-7.5, 7.5, 5)), 160.0)

    assert len(caster.p) > rays.INDEX_FROM  # the world is big enough to be indexed
    indexed = [cone(k) for k in range(200)]
    monkeypatch.setattr(rays, "INDEX_FROM", 10**9)
    everything = [cone(k) for k in range(200)]
    assert all(np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) for a, b in zip(indexed, everything,
                                                                                            strict=True))


@pytest.mark.parametrize(("name", "askew"), [("table_6_5_maze1_path1", 15.0), ("table_6_6_maze1_path2", 15.0),
                                             ("table_6_7_maze1_path3", -15.0), ("table_6_7_maze1_path3", 15.0)])
def test_a_rover_set_out_askew_straightens_along_the_wall(name, askew):
    """Maze 1 with the rover's start turned 15° off the corridor. Straight moves hold the start's
    heading and a veer bends only 8° off it, so before the creep (nlgraph/sim/nodes.py) the
    follower could never undo the misalignment: tables 6.5 and 6.6 timed out, table 6.7 hit a wall."""
    import dataclasses

    world = load_world("maze1")
    world = dataclasses.replace(world, start=dataclasses.replace(world.start, heading=world.start.heading + askew))
    s = simulate(mission(name).instructions, world, seed=0, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s



# set down askew, the follow turns its held heading to the walls it runs along (nlgraph/sim/align.py);
# before, each of these hit a wall or stopped short of one (36 in) or timed out at a wall (48 in)
@pytest.mark.parametrize(("text", "width", "maze_seed", "askew"), [
    ("table_6_7_maze1_path3", 36.0, 1, -15.0), ("table_6_7_maze1_path3", 36.0, 1, 8.0),
    ("while the camera can not see the orange ball, follow the maze", 36.0, 0, 15.0),
    ("while the camera can not see the orange ball, follow the maze", 48.0, 1, 15.0)])
def test_a_rover_set_down_askew_in_a_generated_maze_follows_it_to_the_ball(text, width, maze_seed, askew):
    from nlgraph.sim.generate import maze, to_world

    data = maze(5, 5, width, maze_seed)
    data["start"]["heading"] = (data["start"]["heading"] + askew) % 360.0
    instructions = mission(text).instructions if text.startswith("table") else compile_mission(text).instructions
    s = simulate(instructions, to_world(data), seed=0, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["ball_seen_at_end"]) == ("completed", 0, True), s


def test_table_6_9_set_down_askew_in_maze2_reaches_the_goal():
    """Its own `move forward` loops hold the start's heading: set down 5° off it, the rover drifted
    into a wall short of the goal (a safety stop). Its follow steps' veers now measure the walls."""
    import dataclasses

    world = load_world("maze2")
    world = dataclasses.replace(world, start=dataclasses.replace(world.start, heading=world.start.heading - 5.0))
    s = simulate(mission("table_6_9_maze2_path2").instructions, world, seed=0, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["goal_reached"]) == ("completed", 0, True), s

def test_table_6_9_measured_afresh_as_v214_asks_holds_the_corridor_s_middle():
    """In corridors 25 % narrower (seed 11) table 6.9's sets copied its loop's last reading, 25.3
    in where the rover stood 16.6 in off the wall: it drifted 11 in toward the far wall and its last
    pivot stopped 1 in from it. With `get the left distance` before each set, as V214's help says,
    it reaches the goal (100/100 over the matrix's maze 2 columns, 99/100 as the thesis wrote it)."""
    from nlgraph.sim.generate import to_world, variant

    lines = (ROOT / "corpus" / "table_6_9_maze2_path2.txt").read_text(encoding="utf-8").splitlines()
    sets = [i for i, line in enumerate(lines) if line == "set the measurement value to the left distance"][1:]
    for i in reversed(sets):
        lines.insert(i, "get the left distance")
    compiled = compile_mission("\n".join(lines) + "\n")
    assert "V214" not in [d.code for d in compiled.diagnostics]
    world = to_world(variant(load_world("maze2"), 0.75, 0.0, seed=11))
    s = simulate(compiled.instructions, world, seed=11, record_trace=False).summary
    assert (s["outcome"], s["collisions"], s["goal_reached"]) == ("completed", 0, True), s


def _pings_along(alignment, wall_heading, side=1, veering=True, start=20.0, travel=40.0, jump_at=None):
    """Pings of the pan sensor turned to `side` while the rover drives on along heading 0 beside a
    wall that runs `wall_heading` degrees off it; what the alignment says at the end."""
    said = []
    for inch in range(int(travel) + 1):
        distance = start + side * inch * math.sin(math.radians(wall_heading))
        if jump_at is not None and inch >= jump_at:
            distance += 10.0  # an opening: the wall heard is another one
        said.append(alignment.hear(side, distance, float(inch), 0.0, 0.0, veering))
    return [s for s in said if s is not None]


@pytest.mark.parametrize("side", [1, -1])
@pytest.mark.parametrize("wall_heading", [-15.0, -6.0, 10.0])
def test_the_pan_sensor_measures_the_wall_a_follow_runs_along(side, wall_heading):
    from nlgraph.sim.align import WallAlignment

    (measured,) = _pings_along(WallAlignment(), wall_heading, side)
    assert abs(measured - wall_heading) < 0.5, measured


def test_a_wall_is_not_measured_across_an_opening_or_on_a_plain_move_forward():
    from nlgraph.sim.align import WallAlignment

    assert _pings_along(WallAlignment(), 10.0, veering=False) == []  # `move forward` keeps its heading
    assert _pings_along(WallAlignment(), 10.0, jump_at=20) == []  # 20 in either side of the jump: too short
    assert _pings_along(WallAlignment(), 45.0) == []  # no wall a follow runs along


def test_the_held_heading_turns_to_the_mean_of_the_walls_measured():
    from nlgraph.sim.align import NOISE, HeadingTrim

    trim = HeadingTrim()
    assert trim.correction(-15.0) == -15.0  # set down 15° askew: turned at the first wall
    assert trim.correction(0.5) == 0.0  # the next wall, measured from the turned heading, agrees
    assert trim.correction(NOISE) == 0.0  # one wall a little off the others moves the mean by less
    trim.restart()  # a timed turn ended wherever it got to: a new heading, measured afresh
    assert trim.correction(NOISE / 2) == 0.0 and trim.correction(8.0) != 0.0

def test_turn_left_when_you_can_takes_the_first_opening():
    """`move forward and turn left when you can` drives up maze 1's first leg, waits until the car
    can turn left (the can_turn test of table 4.2), and turns into the second leg, heading west."""
    instructions = compile_mission("move forward and turn left when you can. move forward for 2 seconds. stop.").instructions
    s = simulate(instructions, load_world("maze1"), record_trace=False).summary
    pose = s["final_pose"]
    assert (s["outcome"], s["collisions"], s["safety_stops"]) == ("completed", 0, 0), s
    assert abs(pose["heading_deg"] - 180.0) < 10.0 and pose["x_in"] < 10.0 and pose["y_in"] > 110.0, pose


def test_a_turning_radius_line_with_no_number_is_an_error_not_ignored():
    (error,) = compile_mission("# turning-radius:\nturn left\n").diagnostics
    assert (error.code, error.span.line) == ("E004", 1)
