"""Time pyBModes and rotorfrm on the same decks in the same run; write timing.json.

Called by run.sh inside its venv (`run.sh --timing` runs only this). For the NREL 5-MW
and IEA-15 blades of the comparison (constructed exactly as in run.py), one modal
analysis at rated speed and one 5-speed sweep 0 -> rated, each repeated, after one
warm-up, on a blade already built from its deck (process start and deck reading
excluded on both sides). pyBModes: `RotatingBlade.run(n_modes=6)` and
`campbell_sweep(blade, linspace(0, rated, 5), n_blade_modes=6)`; rotorfrm: one clamped
blade (`blades = 1`, `root = locked`), examples/pybmodes_timing.rs. Wall time (minimum
and median) and process CPU time (user + sys) per call, and the load average around
each side: the machine may be shared, so the minimum wall time and the CPU time are
the estimates of the cost.

pyBModes is timed at its best: numpy's OpenBLAS threads oversubscribe a shared machine
(on 2 loaded cores a modal analysis took 1.28 s with the default threads and 0.138 s
with one), so each case is timed in a fresh interpreter once with
OPENBLAS_NUM_THREADS=1 (also OMP/MKL) and once with the default, both recorded, and the
ratios use the faster configuration per quantity.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import warnings
from importlib import metadata

import numpy as np

warnings.simplefilter("ignore")

from pybmodes.campbell import campbell_sweep  # noqa: E402
from pybmodes.models import RotatingBlade  # noqa: E402

N_MODES = 6
SWEEP_STEPS = 5
NREL = "studies/turbines/nrel-5mw/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
IEA15 = "studies/turbines/iea-15-240-rwt/IEA-15-240-RWT.yaml"


def timed(fn, repeats):
    """Minimum and median wall time [s], the runs, and the process CPU time per call
    [s] of `repeats` calls of fn after one warm-up call."""
    fn()
    times = []
    c0 = time.process_time()
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    cpu = (time.process_time() - c0) / repeats
    return min(times), statistics.median(times), times, cpu


def pybmodes_side(build, rated, repeats):
    blade = build()
    load_before = os.getloadavg()
    m_min, m_med, m_runs, m_cpu = timed(lambda: blade.run(n_modes=N_MODES), repeats)
    omega = np.linspace(0.0, rated, SWEEP_STEPS)
    s_min, s_med, s_runs, s_cpu = timed(
        lambda: campbell_sweep(blade, omega, n_blade_modes=N_MODES), repeats
    )
    return {
        "modal_analysis_min_s": m_min,
        "modal_analysis_median_s": m_med,
        "modal_analysis_runs_s": m_runs,
        "modal_analysis_cpu_s": m_cpu,
        "campbell_sweep_min_s": s_min,
        "campbell_sweep_median_s": s_med,
        "campbell_sweep_runs_s": s_runs,
        "campbell_sweep_cpu_s": s_cpu,
        "load_average_before": list(load_before),
        "load_average_after": list(os.getloadavg()),
        "note": f"RotatingBlade.run(n_modes={N_MODES}); campbell_sweep over "
        f"linspace(0, {rated:g} rpm, {SWEEP_STEPS}), MAC tracking on; "
        f"{repeats} repeats after one warm-up",
    }


BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pybmodes_configured(name, repeats, threads):
    """pyBModes' side of case `name` in a fresh interpreter whose BLAS uses `threads`
    threads (None: the library's default); the configuration is recorded."""
    env = dict(os.environ)
    for k in BLAS_ENV:
        env.pop(k, None)
        if threads is not None:
            env[k] = str(threads)
    out = subprocess.run(
        [sys.executable, __file__, "--child", name, "--repeats", str(repeats)],
        check=True, capture_output=True, text=True, env=env,
    )
    r = json.loads(out.stdout)
    r["blas_threads"] = "default" if threads is None else threads
    return r


def best_of(configs):
    """The per-quantity best of pyBModes' configurations: minimum wall time and CPU
    time of each quantity over the configurations, and which configuration gave it."""
    best = {"configurations": configs}
    for what in ("modal_analysis", "campbell_sweep"):
        for stat in ("min_s", "cpu_s"):
            key = f"{what}_{stat}"
            c = min(configs, key=lambda c: c[key])
            best[key] = c[key]
            best[f"{key}_blas_threads"] = c["blas_threads"]
    return best


def ours_side(exe, case, repeats):
    load_before = os.getloadavg()
    out = subprocess.run([exe, case, str(repeats)], check=True, capture_output=True, text=True)
    r = json.loads(out.stdout)
    r["load_average_before"] = list(load_before)
    r["load_average_after"] = list(os.getloadavg())
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out")
    ap.add_argument("--ours", help="path of the pybmodes_timing example")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    builds = {
        "nrel5mw": (
            lambda: RotatingBlade.from_elastodyn(NREL, elastodyn_compatible=False),
            12.1,
        ),
        "iea15": (
            lambda: RotatingBlade.from_windio(IEA15, n_span=60, rot_rpm=7.56, elastic="auto"),
            7.56,
        ),
    }
    if args.child:
        build, rated = builds[args.child]
        json.dump(pybmodes_side(build, rated, args.repeats), sys.stdout)
        return
    if not (args.out and args.ours):
        ap.error("--out and --ours are required")
    cases = {}
    for name, (build, rated) in builds.items():
        p = best_of([pybmodes_configured(name, args.repeats, t) for t in (1, None)])
        o = ours_side(args.ours, name, args.repeats)
        c = {"rated_rpm": rated, "pybmodes": p, "rotorfrm": o}
        for what in ("modal_analysis", "campbell_sweep"):
            c[f"{what}_ratio"] = p[f"{what}_min_s"] / o[f"{what}_min_s"]
            c[f"{what}_cpu_ratio"] = p[f"{what}_cpu_s"] / max(o[f"{what}_cpu_s"], 1e-3)
        cases[name] = c
        print(
            f"{name}: modal {p['modal_analysis_min_s']:.4f} s vs ours "
            f"{o['modal_analysis_min_s']:.4f} s ({c['modal_analysis_ratio']:.1f}x); sweep "
            f"{p['campbell_sweep_min_s']:.4f} s vs {o['campbell_sweep_min_s']:.4f} s "
            f"({c['campbell_sweep_ratio']:.1f}x)",
            file=sys.stderr,
        )
    out = {
        "what": "pyBModes and rotorfrm timed in the same run on the same decks "
        "(validation/pybmodes/timing.py); ratio = pyBModes' minimum wall time / ours, "
        "cpu_ratio = the same with process CPU time per call (rotorfrm's CPU from "
        "/proc at 10 ms resolution, floored at 1 ms)",
        "pybmodes_version": metadata.version("pybmodes"),
        "numpy_version": metadata.version("numpy"),
        "cpu_count": os.cpu_count(),
        "repeats": args.repeats,
        "cases": cases,
    }
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
