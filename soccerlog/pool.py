"""Run independent tasks (games) in worker processes, handing each result back as it finishes.

Workers are forked where the platform can (they start at once and need no re-import of the caller's
main module) and ignore Ctrl-C: the parent gets it, terminates the pool (the tasks under way are
dropped; each writes its own files, so what finished is kept) and re-raises it. With one worker, or one
task, everything runs in this process.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Callable, Iterable, Sequence
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """One worker per core."""
    return os.cpu_count() or 1


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_tasks(
    fn: Callable[[T], R], tasks: Sequence[T], workers: int, on_result: Callable[[R], None] | None = None
) -> list[R]:
    """``fn(task)`` for every task, `workers` at a time; results in completion order (`on_result` is
    called with each as it arrives). `fn` must be a module-level function (it is pickled)."""
    out: list[R] = []

    def take(results: Iterable[R]) -> None:
        for r in results:
            out.append(r)
            if on_result is not None:
                on_result(r)

    if workers <= 1 or len(tasks) <= 1:
        take(fn(t) for t in tasks)
        return out
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    ctx = multiprocessing.get_context(method)
    pool = ctx.Pool(min(workers, len(tasks)), initializer=_ignore_sigint)
    try:
        take(pool.imap_unordered(fn, tasks))
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
    return out
