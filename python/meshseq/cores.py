"""cores(): how many cores this process may run on (its CPU affinity where the system tells it,
as `taskset` or a container's cpuset set it; else the machine's count). The worker pools of the
matching and of the stride's tries take one worker a core.
may_start_processes(): whether this process may start worker processes at all: not a daemonic
one (a multiprocessing.Pool's worker), which then does their work itself."""

from __future__ import annotations

import multiprocessing as mp
import os


def cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def may_start_processes() -> bool:
    return not mp.current_process().daemon
