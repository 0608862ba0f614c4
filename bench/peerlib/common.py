"""Shared helpers of the peer runs: timing, the eigenvalue agreement, the machine
load, and running a configuration in a child process with a time limit."""

import os
import statistics
import time

import numpy as np


def now():
    return time.perf_counter()


def load_average():
    """The 1, 5 and 15 minute load averages (what `uptime` prints)."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def median(xs):
    return statistics.median(xs) if xs else None


def agreement(ours, theirs):
    """One-to-one (greedy) matching of our values to theirs: the largest relative
    distance |ours - theirs| / |ours|. A peer that returns one copy of a (near-)
    double eigenvalue where we return two shows up here as a large value."""
    left = list(np.asarray(theirs))
    worst = 0.0
    for z in sorted(ours, key=abs):
        if not left:
            return float("inf")
        j = int(np.argmin(np.abs(np.asarray(left) - z)))
        worst = max(worst, abs(left.pop(j) - z) / max(abs(z), 1e-300))
    return float(worst)


def _child(q, fn, args):
    try:
        q.put(("ok", fn(*args)))
    except Exception as e:  # reported to the parent, which records it
        q.put(("error", f"{type(e).__name__}: {e}"))


def with_timeout(fn, args, seconds):
    """fn(*args) in a spawned process (a fresh interpreter: SuperLU cannot be
    interrupted from Python, and PETSc/MPI in the parent must not be forked).
    Returns ("ok", value), ("error", message) or ("timeout", None)."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=_child, args=(q, fn, args))
    p.start()
    deadline = now() + seconds
    out = None
    while now() < deadline:
        try:
            out = q.get(timeout=min(1.0, max(deadline - now(), 0.01)))
            break
        except Exception:  # queue.Empty
            if not p.is_alive() and q.empty():
                break
    if out is None:
        if p.is_alive():
            p.terminate()
            p.join()
            return ("timeout", None)
        p.join()
        return ("error", f"child exited with code {p.exitcode}")
    p.join()
    return out


class SolveCounter:
    """Wraps a solve function: counts the calls and sums their wall time."""

    def __init__(self, solve):
        self._solve = solve
        self.count = 0
        self.time = 0.0

    def __call__(self, b):
        t = now()
        x = self._solve(b)
        self.time += now() - t
        self.count += 1
        return x
