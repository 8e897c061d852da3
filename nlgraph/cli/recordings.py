"""What `nlgraph run` and `nlgraph replay` share for recordings: the options (--record, --video,
--gif, --fps, --speed), their checks before a long run, and writing the files at its end; and
`--live`, which serves the run to Foxglove over a WebSocket on loopback while it runs."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from nlgraph.cli.common import UsageError

if TYPE_CHECKING:  # the simulator's recording side loads only when a run records
    from nlgraph.sim.recording import Recorder, Timeline

MAX_FPS = 60.0
MAX_SPEED = 100.0
FPS, SPEED, RATE, PORT = 10.0, 1.0, 1.0, 8765  # the defaults: None in the parsed options means not given


def add_video_options(parser) -> None:
    parser.add_argument("--video", metavar="OUT.mp4", help="write a video of the run (H.264 MP4, plays in browsers)")
    parser.add_argument("--gif", metavar="OUT.gif", help="write the video as an animated GIF")
    parser.add_argument("--fps", type=float, help=f"video frames per second of video (default {FPS:g})")
    parser.add_argument("--speed", type=float,
                        help=f"sim seconds per video second (default {SPEED:g}: a 40 s run is a 40 s video)")


def add_options(parser) -> None:
    parser.add_argument("--record", metavar="OUT.mcap", help="record the run for Foxglove (MCAP: scene, pose, sonar, "
                        "IMU, camera, sentences; docs/recordings.md)")
    add_video_options(parser)
    parser.add_argument("--live", action="store_true", help="serve the run to Foxglove on ws://127.0.0.1:PORT while "
                        "it runs, in real time")
    parser.add_argument("--rate", type=float, help=f"with --live: sim seconds per wall second (default {RATE:g})")
    parser.add_argument("--port", type=int, help=f"with --live: the WebSocket port (default {PORT})")


def given_or(value, default):
    return default if value is None else value


def refuse_unused(options: dict[str, object], needs: str) -> None:
    """A usage error for options given where nothing uses them: a run never ignores one in silence."""
    given = [name for name, value in options.items() if value is not None]
    if given:
        raise UsageError(f"{' and '.join(given)} {'need' if len(given) > 1 else 'needs'} {needs}, which this run "
                         f"does not have: add it, or leave {' and '.join(given)} out")


def writable(out: str, suffixes: tuple[str, ...], what: str) -> None:
    if Path(out).suffix.lower() not in suffixes:
        raise UsageError(f"{out}: {what}; give a name ending in {' or '.join(suffixes)}")
    folder = Path(out).parent
    if not folder.is_dir() or not os.access(folder, os.W_OK) or Path(out).is_dir():
        raise UsageError(f"{out}: cannot write there")


def check_video_options(args) -> None:
    if args.video:
        writable(args.video, (".mp4",), "the video is an MP4 file")
    if args.gif:
        writable(args.gif, (".gif",), "--gif writes a GIF file")
    if not (args.video or args.gif):
        refuse_unused({"--fps": args.fps, "--speed": args.speed}, "--video OUT.mp4 or --gif OUT.gif")
    if not 0 < given_or(args.fps, FPS) <= MAX_FPS:
        raise UsageError(f"--fps must be greater than 0 and at most {MAX_FPS:g}")
    if not 0 < given_or(args.speed, SPEED) <= MAX_SPEED:
        raise UsageError(f"--speed must be greater than 0 and at most {MAX_SPEED:g}")


def check_options(args) -> None:
    """Fail before a long run, not after it."""
    if args.record:
        writable(args.record, (".mcap",), "a recording is an MCAP file")
    check_video_options(args)
    if not args.live:  # (the ROS runs, which --rate paces too, are checked elsewhere)
        refuse_unused({"--rate": args.rate}, "--live, --ros2 or --ros1")
        refuse_unused({"--port": args.port}, "--live")
    if not 0 < given_or(args.rate, RATE) <= MAX_SPEED:
        raise UsageError(f"--rate must be greater than 0 and at most {MAX_SPEED:g}")
    if not 1 <= given_or(args.port, PORT) <= 65535:
        raise UsageError("--port must be from 1 to 65535")
    if (args.record or args.video or args.gif or args.live) and (args.seeds is not None or args.worlds):
        raise UsageError("--record, --video, --gif and --live show one run; leave them out with --seeds/--worlds")
    _require_extra(args)


def _require_extra(args) -> None:
    """The recording extra's packages, checked before the run."""
    needed = []
    if args.record or args.live:
        needed.append(("foxglove", "foxglove-sdk"))
    if args.video or args.gif:
        needed.append(("imageio_ffmpeg", "imageio-ffmpeg"))
    for module, package in needed:
        try:
            __import__(module)
        except ImportError:
            raise UsageError(f"{package} is not installed; install the recording extra: "
                             "pip install 'nlgraph[record]'") from None


def wanted(args) -> bool:
    return bool(args.record or args.video or args.gif or args.live)


def observer_for(args, mission: str, stream) -> Recorder | None:
    if not wanted(args):
        return None
    from nlgraph.cli.live import LiveView
    from nlgraph.sim.recording import Recorder

    if args.live:
        view = LiveView(mission, given_or(args.rate, RATE), given_or(args.port, PORT))
        print(f"live: open Foxglove and connect to ws://127.0.0.1:{view.server.port}", file=stream)
        return view
    return Recorder(mission)


def _write_whole(out: str, write) -> None:
    """`write(path)` to a temporary file beside `out`, renamed over it when complete; a failure
    leaves the old file and no partial one."""
    partial = _temporary(out)
    try:
        write(partial)
        os.replace(partial, out)
    finally:
        if os.path.exists(partial):
            os.remove(partial)


def write_videos(args, timeline: Timeline) -> None:
    from nlgraph.sim.video import write_video

    for out in (args.video, args.gif):
        if out:
            _write_whole(out, lambda path: write_video(timeline, path, given_or(args.fps, FPS),
                                                                  given_or(args.speed, SPEED)))


def _temporary(out: str) -> str:
    """Beside the output, with the same suffix (ffmpeg picks the format by it); renamed when whole."""
    path = Path(out)
    return str(path.with_name(f".{path.stem}.partial{path.suffix}"))


def write_files(args, observer: Recorder | None) -> None:
    """The recording and videos of the run that `observer` watched."""
    if observer is None or observer.timeline is None:
        return
    if args.record:
        from nlgraph.sim.mcap import write_mcap

        timeline = observer.timeline
        _write_whole(args.record, lambda path: write_mcap(timeline, path))
    write_videos(args, observer.timeline)
