"""`nlgraph replay FILE.mcap`: a plot or video made again from a recording, without simulating."""

from __future__ import annotations

import bisect
import sys
from pathlib import Path

from nlgraph.cli import recordings
from nlgraph.cli.common import UsageError, write_output
from nlgraph.diagnostics import CompileError, render


def run(args) -> int:
    if not (args.plot or args.video or args.gif):
        raise UsageError("say what to make from the recording: --plot OUT.png, --video OUT.mp4 or --gif OUT.gif")
    if args.plot and Path(args.plot).suffix.lower() != ".png":
        raise UsageError(f"{args.plot}: the plot is a PNG picture; give a name ending in .png")
    recordings.check_video_options(args)
    if not Path(args.file).is_file():
        raise UsageError(f"{args.file}: no such recording")
    try:
        from nlgraph.sim.mcap import read_mcap

        timeline = read_mcap(args.file)
    except RuntimeError as missing:  # the recording extra is not installed
        raise UsageError(str(missing)) from None
    except CompileError as error:  # the world inside the recording does not load
        for diagnostic in error.diagnostics:
            print(render(diagnostic, None), file=sys.stderr)
        return 1
    except Exception as error:  # a damaged or foreign file: say so, never a traceback
        print(f"{args.file}: error: not a readable nlgraph recording ({error})", file=sys.stderr)
        return 1
    if args.plot:
        from nlgraph.sim.plot import encode_png, plot_run

        times = [p[0] for p in timeline.poses]
        starts = []
        for entry in timeline.running:  # where each instruction started: the pose at that time
            k = bisect.bisect_right(times, entry.t)
            if k:
                starts.append((entry.inst, timeline.poses[k - 1][1], timeline.poses[k - 1][2]))
        path = [(x, y) for _, x, y, _ in timeline.poses] or [(timeline.world.start.x, timeline.world.start.y)]
        summary = {"outcome": timeline.summary.get("outcome", "?"), "sim_time_s": timeline.summary.get("sim_time_s", 0.0),
                   "seed": timeline.seed}
        write_output(encode_png(plot_run(timeline.world, path, starts, summary, Path(args.file).name)), args.plot)
    recordings.write_videos(args, timeline)
    return 0


def register(sub) -> None:
    parser = sub.add_parser("replay", help="make a plot or video again from a recording (--record), without simulating")
    parser.add_argument("file", metavar="FILE.mcap", help="a recording made by `nlgraph run --record`")
    parser.add_argument("--plot", metavar="OUT.png", help="write a top-down picture of the path")
    recordings.add_video_options(parser)
    parser.set_defaults(func=run)
