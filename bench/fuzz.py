"""Fuzzing campaign, one command: `python bench/fuzz.py [--missions N] [--arrays N] [--worlds N] [--jobs N]`.

Seeded random inputs in three families — mission texts (word salads from the lexicon, mutated
corpus sentences, random characters), instruction arrays (mutated compiled missions, random
JSON) and world files (random YAML, mutated built-in worlds) — each run through what a user's
command runs (compile + verify, verify, load a world). Prints, per family: inputs, crashes (any
exception but a located CompileError), hangs (over 2 s), p50/p99/max time and peak RSS.
Target: 0 crashes, 0 hangs.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from nlgraph.compiler import compile_mission  # noqa: E402
from nlgraph.diagnostics import CompileError, Source  # noqa: E402
from nlgraph.grammar.lexicon import load_lexicon  # noqa: E402
from nlgraph.sim.world import builtin_worlds, parse_world  # noqa: E402
from nlgraph.verify import verify_instructions  # noqa: E402
from nlgraph.verify.cfg import parse_instruction_json  # noqa: E402

HANG_SECONDS = 2.0
CHUNK = 500


def _corpus_lines() -> list[str]:
    """The thesis missions' lines and the accepted paraphrases (each case whole): every sentence
    form nlgraph reads, to mutate."""
    lines = []
    for path in sorted((ROOT / "corpus").glob("*.txt")):
        lines += [line for line in path.read_text(encoding="utf-8").splitlines() if line and not line.startswith("#")]
    accepted = (ROOT / "corpus" / "paraphrases" / "accepted.txt").read_text(encoding="utf-8")
    cases = accepted.split("\n=== ")[1:]
    return lines + [case.partition("\n")[2].strip() for case in cases if case.partition("\n")[2].strip()]


def mission_text(rng: random.Random, words: list[str], lines: list[str]) -> str:
    kind = rng.randrange(4)
    if kind == 0:  # word salad from the lexicon
        return " ".join(rng.choice(words) for _ in range(rng.randint(1, 30)))
    if kind == 1:  # a corpus sentence with words inserted, dropped or replaced
        parts = rng.choice(lines).split()
        for _ in range(rng.randint(1, 4)):
            op = rng.randrange(3)
            k = rng.randrange(len(parts) + 1)
            if op == 0:
                parts.insert(k, rng.choice(words))
            elif op == 1 and parts:
                parts.pop(min(k, len(parts) - 1))
            elif parts:
                parts[min(k, len(parts) - 1)] = rng.choice(words + ["42", "-1", "1e9", "\x1b[2J", "é", ":", "#"])
        return " ".join(parts)
    if kind == 2:  # random characters, newlines, indentation
        alphabet = "abcdefghij klmnop,.:;!?#-\n\t0123456789\"'()"
        return "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 200)))
    # several corpus lines, shuffled and indented at random
    picked = rng.sample(lines, k=min(len(lines), rng.randint(1, 8)))
    return "\n".join(" " * rng.choice([0, 0, 4, 8]) + line + rng.choice(["", ".", ":", ","]) for line in picked)


def _mutated_value(rng: random.Random):
    return rng.choice([None, True, -1, 0, 1, 10**30, 1.5, float("nan"), "", "x", "left_distance", [], {}, [1, 2],
                       {"status": "active"}, "check", "loop_wait", 2**62])


def instruction_array(rng: random.Random, arrays: list[list[dict]]) -> str:
    if rng.random() < 0.1:
        return rng.choice(["[]", "{}", "[1, 2]", "null", "[" * rng.randint(1, 3000), '[{"tier": ' + "9" * 5000 + "}]"])
    array = json.loads(json.dumps(rng.choice(arrays)))
    for _ in range(rng.randint(1, 5)):
        ins = rng.choice(array)
        target = ins if rng.random() < 0.6 or not isinstance(ins.get("parameters"), dict) else ins["parameters"]
        key = rng.choice(list(target) + ["extra", "forever", "all", "any"])
        target[key] = _mutated_value(rng)
    return json.dumps(array, allow_nan=True)


def world_text(rng: random.Random, worlds: list[str]) -> str:
    if rng.random() < 0.3:
        return rng.choice(["", "[]", "walls: 5", "start: {}", "[" * 3000, "a: &a [1]\nb: [*a, *a]",
                           "walls:\n  - [0, 0, !!float abc, 0]\nstart: {x: 0, y: 0}",
                           "walls:\n  - [0, 0, 1e999, 0]\nstart: {x: 1, y: 1}"])
    lines = rng.choice(worlds).splitlines()
    for _ in range(rng.randint(1, 4)):
        k = rng.randrange(len(lines))
        op = rng.randrange(3)
        if op == 0:
            lines[k] = lines[k].replace(rng.choice("0123456789"), rng.choice(["-", ".nan", "1e400", "x", "", "[", "9" * 50]))
        elif op == 1:
            lines.pop(k)
        else:
            lines.insert(k, rng.choice(["  - [0, 0, 0, 0]", "start: {x: .inf, y: 0}", "ball: 3", "goal: {x_min: 5}",
                                        "wall_thickness: 1000", "boxes: [{x: 0}]", "\t- junk"]))
    return "\n".join(lines)


def run_chunk(task: tuple[str, int, int]) -> tuple[str, list[float], list[str], int]:
    family, seed, count = task
    rng = random.Random(seed)
    lexicon = load_lexicon()
    words = sorted({w for phrase in lexicon.phrases for w in phrase})
    lines = _corpus_lines()
    arrays = [compile_mission(line).instructions for line in lines if compile_mission(line).ok]
    worlds = [(ROOT / "nlgraph" / "sim" / "worlds" / f"{n}.yaml").read_text(encoding="utf-8") for n in builtin_worlds()]
    times, crashes = [], []
    for _ in range(count):
        if family == "missions":
            text = mission_text(rng, words, lines)
        elif family == "arrays":
            text = instruction_array(rng, arrays)
        else:
            text = world_text(rng, worlds)
        started = time.perf_counter()
        try:
            if family == "missions":
                result = compile_mission(text, "fuzz.txt", lexicon)
                if result.ok:
                    verify_instructions(result.instructions, result.source)
            elif family == "arrays":
                source = Source("fuzz.json", text)
                instructions, diagnostics = parse_instruction_json(text, source)
                if instructions is not None:
                    verify_instructions(instructions, source)
            else:
                parse_world(text, "fuzz.yaml")
        except CompileError:
            pass  # a located error: what bad input should get
        except Exception as exc:  # noqa: BLE001 - every other exception is a crash to report
            crashes.append(f"{family}: {exc.__class__.__name__}: {str(exc)[:120]} <- {text[:120]!r}")
        times.append(time.perf_counter() - started)
    return family, times, crashes, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--missions", type=int, default=100_000)
    parser.add_argument("--arrays", type=int, default=20_000)
    parser.add_argument("--worlds", type=int, default=2_000)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    tasks = []
    for family, total in (("missions", args.missions), ("arrays", args.arrays), ("worlds", args.worlds)):
        for start in range(0, total, CHUNK):
            tasks.append((family, len(tasks), min(CHUNK, total - start)))  # the seed: the chunk's number
    started = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        results = list(pool.map(run_chunk, tasks))
    print(f"{'family':10s} {'inputs':>8s} {'crashes':>8s} {'hangs':>6s} {'p50 ms':>8s} {'p99 ms':>8s} {'max ms':>8s} {'peak RSS MB':>12s}")
    all_crashes = []
    for family in ("missions", "arrays", "worlds"):
        times = sorted(t for f, ts, _, _ in results if f == family for t in ts)
        crashes = [c for f, _, cs, _ in results if f == family for c in cs]
        rss = max((r for f, _, _, r in results if f == family), default=0) / 1024
        if not times:
            continue
        hangs = sum(t > HANG_SECONDS for t in times)
        p = lambda q: 1000 * times[min(len(times) - 1, int(q * len(times)))]  # noqa: E731
        print(f"{family:10s} {len(times):8d} {len(crashes):8d} {hangs:6d} {p(0.5):8.2f} {p(0.99):8.2f} "
              f"{1000 * times[-1]:8.1f} {rss:12.0f}")
        all_crashes += crashes
    print(f"{sum(len(ts) for _, ts, _, _ in results)} inputs in {time.perf_counter() - started:.0f} s on {args.jobs} processes"
          " (target: 0 crashes, 0 hangs over 2 s)")
    for crash in all_crashes[:20]:
        print("  " + crash)


if __name__ == "__main__":
    main()
