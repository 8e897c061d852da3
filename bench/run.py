"""Benchmarks, one command: `python bench/run.py [compile|memory|verify|sim|scale|cold|record|prove|ros]...` (all by default).

Every figure is measured in this run and printed beside the ratio that matters, so a noisy
machine shows up as noise in both numbers rather than as a wrong conclusion.
Targets: compile >= 10,000 sentences/s warm and linear; verify 100k instructions <= 1 s and
linear; simulate the maze missions >= 1,000x real time (headless, all sensors and the camera);
a recorded run <= 1.3x the plain run.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.grammar.lexicon import load_lexicon  # noqa: E402

CORPUS = sorted((ROOT / "corpus").glob("*.txt"))


def corpus_lines() -> list[str]:
    lines = []
    for path in CORPUS:
        lines += [line for line in path.read_text(encoding="utf-8").splitlines() if line and not line.startswith("#")]
    return lines


def best_of(runs: int, fn) -> float:
    """The median CPU time of `runs` calls (CPU time: another process on the machine does not
    count against us; the median: one lucky or unlucky run does not decide)."""
    return timed(runs, fn).cpu


@dataclass(frozen=True)
class Timing:
    """Seconds of repeated calls: CPU, median and best; wall, median."""

    cpu: float
    cpu_min: float
    wall: float


def timed(runs: int, fn) -> Timing:
    cpu, wall = [], []
    for _ in range(runs):
        started, started_wall = time.process_time(), time.perf_counter()
        fn()
        cpu.append(time.process_time() - started)
        wall.append(time.perf_counter() - started_wall)
    return Timing(statistics.median(cpu), min(cpu), statistics.median(wall))


def verdict(met: bool) -> str:
    return "met" if met else "NOT met"


def bench_compile() -> None:
    lexicon = load_lexicon()
    lines = corpus_lines()
    text = "\n".join(lines) + "\n"
    compile_mission(text, lexicon=lexicon)  # warm: parser tables, macro templates
    seconds = best_of(30, lambda: compile_mission(text, lexicon=lexicon))
    rate = len(lines) / seconds
    print(f"compile: corpus ({len(lines)} sentences) {rate:,.0f} sentences/s warm, median CPU of 30 "
          f"(target >= 10,000: {verdict(rate >= 10_000)})")
    previous = None
    for size in (1_000, 10_000, 100_000):
        mission = "\n".join(lines[i % len(lines)] for i in range(size)) + "\n"
        runs = 3 if size < 100_000 else 1
        seconds = best_of(runs, lambda: compile_mission(mission, lexicon=lexicon))
        growth = f", x{seconds / previous:.1f} for x10 sentences" if previous else ""
        print(f"compile: {size:>7,} sentences {seconds:8.3f} s ({size / seconds:,.0f}/s){growth}")
        previous = seconds


def bench_memory() -> None:
    """Peak memory of `nlgraph compile -o` on 100k sentences beside `nlgraph check` of the same
    file, each a new process: the JSON is written in pieces, so compiling costs no more than checking."""
    import subprocess
    import tempfile

    lines = corpus_lines()
    measure = ("import resource, sys; from nlgraph.cli import main; main(sys.argv[1:]); "
               "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)")
    with tempfile.TemporaryDirectory() as folder:
        mission = Path(folder) / "big.txt"
        mission.write_text("\n".join(lines[i % len(lines)] for i in range(100_000)) + "\n", encoding="utf-8")
        peaks = {}
        for command in (["check", str(mission)], ["compile", str(mission), "-o", str(Path(folder) / "big.json")]):
            done = subprocess.run([sys.executable, "-c", measure, *command], capture_output=True, text=True, check=False)
            peaks[command[0]] = int(done.stderr.strip().splitlines()[-1]) / 1024  # ru_maxrss: KiB on Linux
        size = (Path(folder) / "big.json").stat().st_size / 1e6
    ratio = peaks["compile"] / peaks["check"]
    print(f"memory:  100,000 sentences: check peaks at {peaks['check']:,.0f} MB, compile -o ({size:,.0f} MB of JSON) "
          f"at {peaks['compile']:,.0f} MB: x{ratio:.2f} (target <= x1.1: {verdict(ratio <= 1.1)})")


def program_of(size: int) -> list[dict]:
    """A generated instruction array of about `size` instructions: corpus missions, repeated."""
    text = "\n".join(corpus_lines()) + "\n"
    unit = len(compile_mission(text).instructions)
    mission = text * max(1, round(size / unit))
    return compile_mission(mission).instructions


def bench_verify() -> None:
    from nlgraph.verify import verify_instructions

    previous = None
    for size in (1_000, 10_000, 100_000):
        program = program_of(size)
        seconds = best_of(3 if size < 100_000 else 2, lambda: verify_instructions(program))
        growth = f", x{seconds / previous:.1f} for x10 instructions" if previous else ""
        print(f"verify:  {len(program):>7,} instructions {seconds:8.3f} s{growth}"
              + ("  (target <= 1 s)" if size == 100_000 else ""))
        previous = seconds


def bench_sim() -> None:
    from nlgraph.sim.loop import DT, simulate
    from nlgraph.sim.physics import Physics, RoverSpec
    from nlgraph.sim.world import load_world

    for name in ("table_6_5_maze1_path1", "table_6_6_maze1_path2", "table_6_7_maze1_path3",
                 "table_6_8_maze2_path1", "table_6_9_maze2_path2"):
        compiled = compile_mission((ROOT / "corpus" / f"{name}.txt").read_text(encoding="utf-8"))
        world = load_world(compiled.program.world)
        rover = RoverSpec(turning_radius=compiled.program.turning_radius or 0.0)  # as `nlgraph run` drives it
        result = simulate(compiled.instructions, world, seed=0, spec=rover, record_trace=False)
        sim_time = result.summary["sim_time_s"]
        full = timed(3, lambda: simulate(compiled.instructions, world, seed=0, spec=rover, record_trace=False))
        every_frame = timed(3, lambda: simulate(compiled.instructions, world, seed=0, spec=rover, record_trace=False,
                                                cull_camera=False))
        steps = int(sim_time / DT)

        def physics_alone():
            physics = Physics(world, RoverSpec())
            for k in range(steps):
                physics.step(6.0, 0.2 if (k // 200) % 2 else -0.2, DT)

        floor = timed(3, physics_alone)
        rtf = sim_time / full.cpu
        print(f"sim:     {name:24s} {sim_time:6.1f} s simulated: {rtf:6.0f}x real time (CPU, median of 3; best "
              f"{sim_time / full.cpu_min:.0f}x, wall {sim_time / full.wall:.0f}x) — every frame rendered: "
              f"{sim_time / every_frame.cpu:5.0f}x; physics alone: {sim_time / floor.cpu:6.0f}x; full/physics cost "
              f"x{full.cpu / floor.cpu:.1f}  (target >= 1000x: {verdict(rtf >= 1000)})")


def bench_scale() -> None:
    """The same mission for the same simulated time in a generated maze of 3 x 3 cells and one of
    40 x 40 (hundreds of walls): the big world may cost at most twice the small one."""
    from nlgraph.sim.generate import maze, to_world
    from nlgraph.sim.loop import simulate

    compiled = compile_mission((ROOT / "corpus" / "table_6_7_maze1_path3.txt").read_text(encoding="utf-8"))
    costs = {}
    for cells in (3, 40):
        world = to_world(maze(cells, cells, 48.0, 1))
        costs[cells] = best_of(3, lambda w=world: simulate(compiled.instructions, w, max_time=30.0, record_trace=False))
        print(f"scale:   {cells:2d} x {cells:2d} maze, {len(world.walls):4d} walls: {30.0 / costs[cells]:5.0f}x real time")
    ratio = costs[40] / costs[3]
    print(f"scale:   the big world costs x{ratio:.2f} the small one (target <= x2: {verdict(ratio <= 2.0)})")


def bench_cold() -> None:
    """`nlgraph check` on a one-line mission, as a new process, against the import floor of its
    dependencies (lark, nltk, networkx) in the same run: median wall time of 9 of each."""
    import subprocess
    import tempfile

    # Both with their bytecode written, as `pip install` leaves them: with PYTHONDONTWRITEBYTECODE
    # set (this machine sets it) an editable checkout compiles nlgraph's 80 modules at every start
    # (0.1 s), while the dependencies' wheels came compiled; one unmeasured run of each writes it.
    cache = tempfile.mkdtemp(prefix="nlgraph-pycache-")
    env = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = cache

    def wall(command: list[str]) -> float:
        started = time.perf_counter()
        subprocess.run(command, check=False, capture_output=True, env=env)
        return time.perf_counter() - started

    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as handle:
        handle.write("move forward for 2 seconds\n")
    commands = ([sys.executable, "-c", "import lark, nltk, networkx"],
                [sys.executable, "-m", "nlgraph.cli", "check", handle.name])
    for command in commands:
        wall(command)
    # taken in turns, so a machine that slows down for a while slows both alike
    times = [[wall(command) for command in commands] for _ in range(9)]
    floor, check = (statistics.median(column) for column in zip(*times, strict=True))
    print(f"cold:    nlgraph check {check:.3f} s, import floor {floor:.3f} s: x{check / floor:.2f} "
          f"(target <= x1.25: {verdict(check / floor <= 1.25)})")


def _cpu_with_children() -> float:
    """CPU time of this process and the children it waited for (ffmpeg encodes the videos)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def bench_record() -> None:
    """Recording overhead: a run with the recording observer and its MCAP file (target <= 1.3x
    the plain run), and with a video as well, as ratios of the plain run measured here."""
    import tempfile

    from nlgraph.sim.loop import simulate
    from nlgraph.sim.mcap import write_mcap
    from nlgraph.sim.recording import Recorder
    from nlgraph.sim.video import write_video
    from nlgraph.sim.world import load_world

    text = (ROOT / "corpus" / "table_6_7_maze1_path3.txt").read_text(encoding="utf-8")
    instructions = compile_mission(text).instructions
    world = load_world("maze1")
    folder = Path(tempfile.mkdtemp())

    def recorded(video: bool) -> None:
        recorder = Recorder(text)
        simulate(instructions, world, seed=0, record_trace=False, observer=recorder)
        assert recorder.timeline is not None
        write_mcap(recorder.timeline, folder / "run.mcap")
        if video:
            write_video(recorder.timeline, folder / "run.mp4")

    def median(fn, runs: int = 5) -> float:
        times = []
        for _ in range(runs):
            started = _cpu_with_children()
            fn()
            times.append(_cpu_with_children() - started)
        return statistics.median(times)

    plain = median(lambda: simulate(instructions, world, seed=0, record_trace=False))
    record = median(lambda: recorded(False))
    video = median(lambda: recorded(True), 3)
    size = (folder / "run.mcap").stat().st_size
    print(f"record:  plain run {plain:.3f} s, recorded {record:.3f} s = x{record / plain:.2f} "
          f"({'met' if record / plain <= 1.3 else 'NOT met'}: target <= 1.3x), MCAP {size / 1e6:.2f} MB; "
          f"with an MP4 video {video:.3f} s = x{video / plain:.2f}")


def bench_prove() -> None:
    """Model checking (SPIN): states, time and memory of the safety property for every corpus
    mission, and for missions ten times longer (each mission's text ten times over)."""
    from nlgraph.verify.prove import ToolMissing, check

    try:
        for path in CORPUS:
            text = path.read_text(encoding="utf-8")
            for label, mission in (("", text), (" x10", "\n".join([text] * 10))):
                compiled = compile_mission(mission)
                result = check(compiled.instructions, "safety", time_limit=300)
                print(f"prove:   {path.stem + label:28s} {len(compiled.instructions):5d} instructions  "
                      f"{result.status:12s} {result.states:>11,} states {result.seconds:7.2f} s {result.memory_mb:6.0f} MB"
                      + (f"  ({result.note})" if result.note else ""))
    except ToolMissing as missing:
        print(f"prove:   skipped: {missing}")
    bench_branches()


def bench_branches() -> None:
    """Edges no path takes (z3, each loop unrolled 3 passes): states and time for every corpus
    mission and ten times longer, under the static world."""
    try:
        from nlgraph.verify.branches import branches
    except ImportError:
        print("branches: skipped: z3 is not installed (pip install 'nlgraph[prove]')")
        return
    for path in CORPUS:
        text = path.read_text(encoding="utf-8")
        for label, mission in (("", text), (" x10", "\n".join([text] * 10))):
            compiled = compile_mission(mission)
            found = branches(compiled.instructions, time_limit=300)
            print(f"branches: {path.stem + label:27s} {len(compiled.instructions):5d} instructions  "
                  f"{'complete' if found.complete else 'inconclusive':12s} {found.states:>9,} states "
                  f"{found.seconds:7.2f} s  {len(found.never)} edges never taken" + (f"  ({found.note})" if found.note else ""))


def bench_ros() -> None:
    """The transports side by side: bench/ros.py."""
    import runpy

    runpy.run_path(str(ROOT / "bench" / "ros.py"), run_name="bench_ros")["main"]([])


BENCHES = {"compile": bench_compile, "memory": bench_memory, "verify": bench_verify, "sim": bench_sim,
           "scale": bench_scale, "cold": bench_cold, "record": bench_record, "prove": bench_prove, "ros": bench_ros}


def main(argv: list[str]) -> None:
    import argparse

    parser = argparse.ArgumentParser(prog="bench/run.py", description=__doc__.split("\n")[0])
    parser.add_argument("bench", nargs="*", metavar="BENCH",
                        help=f"which to run, any of: {', '.join(BENCHES)} (all by default)")
    chosen = parser.parse_args(argv).bench or list(BENCHES)
    unknown = [name for name in chosen if name not in BENCHES]
    if unknown:
        parser.error(f"no bench named {', '.join(unknown)}; choose from {', '.join(BENCHES)}")
    for name in chosen:
        BENCHES[name]()


if __name__ == "__main__":
    main(sys.argv[1:])
