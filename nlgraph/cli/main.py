"""The `nlgraph` command: argument parsing and dispatch to one module per command.

Side effects (files, terminal, exit codes) live in the commands; every stage they call is pure.
Exit codes: 0 success (warnings allowed), 1 errors in the input, 2 usage or I/O problems
(run: 3 when the mission did not complete), 70 a bug in nlgraph itself.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from nlgraph import __version__
from nlgraph.cli.common import EXIT_INTERNAL, EXIT_USAGE, UsageError

# each command and the module nlgraph.cli.MODULE that registers it (prove's registers export too)
COMMANDS = {"check": "check", "compile": "compile", "explain": "explain", "graph": "graph", "prove": "prove",
            "export": "prove", "run": "run", "replay": "replay", "node": "node", "worlds": "worlds"}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The whole command line; with `command`, only that subcommand's options are built (and its
    module imported): the others are names argparse will not parse, so `nlgraph check` does not
    load what `prove`, `run` or `node` need (bench/run.py cold)."""
    parser = argparse.ArgumentParser(prog="nlgraph", description="Program a rover in plain English.")
    parser.add_argument("--version", action="version", version=f"nlgraph {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    loaded = dict.fromkeys(COMMANDS.values()) if command is None else {COMMANDS[command]: None}
    for module in loaded:
        importlib.import_module(f"nlgraph.cli.{module}").register(sub)
    for name, module in COMMANDS.items():
        if module not in loaded:
            sub.add_parser(name)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser(argv[0] if argv and argv[0] in COMMANDS else None)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as error:
        print(f"nlgraph: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except ImportError as error:  # a missing extra or a broken install: the message says what to install
        print(f"nlgraph: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("nlgraph: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Exception as error:  # a bug of ours: say so in one paragraph, not a traceback
        if os.environ.get("NLGRAPH_DEBUG"):
            raise
        print(f"nlgraph: internal error: {type(error).__name__}: {error}\n"
              "  this is a bug in nlgraph, not in your input: please report it with the input that caused it "
              "(NLGRAPH_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_INTERNAL
