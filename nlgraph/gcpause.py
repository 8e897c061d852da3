"""Pause the cyclic garbage collector around a pure, allocation-heavy stage.

Compiling or verifying 100k instructions makes millions of small containers that stay alive until
the stage ends; generational collections re-scan them again and again and make the stages grow
faster than linearly. Nothing in these stages makes reference cycles that need collecting early.
A simulation is the same: its nodes, ports and events are alive until the run ends, and the
collections its per-tick allocations set off cost about a fifth of its time (measured on table 6.7).
"""

from __future__ import annotations

import functools
import gc


def paused_gc(function):
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        was_enabled = gc.isenabled()
        gc.disable()
        try:
            return function(*args, **kwargs)
        finally:
            if was_enabled:
                gc.enable()

    return wrapper
