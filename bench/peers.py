#!/usr/bin/env python3
"""Side-by-side timing of rotorfrm's Krylov–Schur against ARPACK and SLEPc, each peer
configured as a knowledgeable user would, on the same pencils.

The pencils (A, E) of Eq. (12) are written by the bench binary
(`cargo run --release --bin bench -- --export target/pencils`) as MatrixMarket
files with the shift σ, nev, ncv and tolerance rotorfrm uses (meta.json). For each
pencil this script runs, in `--rounds` interleaved rounds (every configuration once
per round, ours first, so that a change of machine load hits all of them alike):

* ours: `bench --solve-pencil DIR` (our `krylov_schur` on the same files, in a
  fresh process that runs it twice and reports the second, warm run);
* ARPACK (SciPy `eigs`) on OP = (A − σE)⁻¹E with every factorization of
  `peerlib/arpack.py` (SuperLU after a row matching and AMD, UMFPACK, and SciPy's
  default `splu` as the naive configuration), each run in a child process with a
  time limit (SuperLU cannot be interrupted; the timing is taken in the child);
* SLEPc Krylov–Schur, shift-and-invert, with every LU of `peerlib/slepc.py` (MUMPS
  with an explicit ordering, UMFPACK, and MUMPS's automatic ordering as the naive
  configuration);
* `scipy.linalg.eig(A, E)` (LAPACK QZ) on the small pencils, against our dense path
  (timed by the bench binary, bench/scaling.json).

Per configuration it records the medians of the rounds (total, factorization, solve
time and count, iterations), the factor fill nnz(L + U) and the ordering the package
reports it used, and the eigenvalue agreement with ours; per peer the best
configuration (smallest median total among those that converged to the same
eigenvalues as ours, within AGREEMENT_LIMIT); the lower bounds
(each library's factorization + 2·nev of its solves, from the same runs). Results:
bench/peers.json.

Usage: bash bench/peers.sh   (installs the Debian packages, exports, runs this)
       python3 bench/peers.py [--pencils target/pencils] [--out bench/peers.json]
                              [--rounds 3] [--elements 100,300] [--naive-timeout 300]
"""

import argparse
import glob
import json
import os
import platform
import subprocess
import sys

import numpy as np
import scipy
import scipy.io
import scipy.linalg
import scipy.sparse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from peerlib import arpack, common, suitesparse  # noqa: E402
from peerlib.common import agreement, load_average, median, now  # noqa: E402

# a configuration whose first round takes more than SLOW_FACTOR × the fastest of its
# peer and more than SLOW_SECONDS runs only once (the naive ones, SuperLU's MMD)
SLOW_FACTOR = 8.0
SLOW_SECONDS = 5.0
# a configuration whose eigenvalues differ from ours by more than this (relative, any
# of the nev) found other eigenvalues than the rest: it is recorded, not a "best".
# The agreement of the same eigenvalues is limited by their conditioning (the free
# rotation pair is defective, the blade pairs nearly double): up to ≈ 1e-2 here.
AGREEMENT_LIMIT = 0.05


def ours_round(bench, d, nev):
    out = json.loads(
        subprocess.run([bench, "--solve-pencil", d, "--repeats", "2"], check=True,
                       capture_output=True, text=True).stdout
    )
    f = out["factorization_runs"][-1]
    return {
        "total": out["krylov_schur_runs"][-1],
        "factorization": f,
        "solve_one": out["solve"],
        "lower_bound": f + 2 * nev * out["solve"],
        "solves": out["operator_applications"],
        "iterations": out.get("restarts"),
        "eigenvalues": out["eigenvalues"],
    }


def summarise(runs, nev):
    """Medians over the rounds, and the per-run lower bound factorization + 2·nev
    mean solves."""
    ok = [r for r in runs if "total" in r]
    if not ok:
        return {}
    s = {
        "rounds": len(ok),
        "total_runs": [r["total"] for r in ok],
        "total": median([r["total"] for r in ok]),
        "factorization": median([r["factorization"] for r in ok]),
    }
    if all(r.get("solves") for r in ok) and "solve_total" in ok[0]:
        s["solve_total"] = median([r["solve_total"] for r in ok])
        s["solves"] = int(median([r["solves"] for r in ok]))
        s["solve_mean"] = median([r["solve_total"] / r["solves"] for r in ok])
        s["lower_bound"] = median(
            [r["factorization"] + 2 * nev * r["solve_total"] / r["solves"] for r in ok]
        )
    for k in ["iterations", "solves"]:
        if all(r.get(k) is not None for r in ok):
            s[f"{k}_runs"] = [r[k] for r in ok]
    for k in ["iterations", "operator_applications", "converged", "fill", "ordering_used",
              "fill_estimate_infog20", "mumps_infog7", "mumps_icntl7_requested", "fallback",
              "solver", "lu_factor_events"]:
        if k in ok[-1] and ok[-1][k] is not None:
            s[k] = ok[-1][k]
    return s


def parse_args():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pencils", default="target/pencils")
    ap.add_argument("--out", default="bench/peers.json")
    ap.add_argument("--scaling", default="bench/scaling.json")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--bench", default="target/release/bench")
    ap.add_argument("--naive-timeout", type=float, default=300.0,
                    help="time limit [s] of the naive ARPACK/SuperLU run")
    ap.add_argument("--config-timeout", type=float, default=120.0,
                    help="time limit [s] of the other ARPACK runs")
    ap.add_argument("--cache", default="target/peers_cache",
                    help="directory for the pencils as .npz (fast loading in child processes)")
    ap.add_argument("--dense-max-order", type=int, default=1300)
    ap.add_argument("--elements", default="", help="comma list, default: all exported")
    return ap.parse_args()


class Session:
    """State carried from pencil to pencil: which configurations are known not to
    finish or not to be available in this build."""

    def __init__(self, args):
        self.args = args
        self.skip = {}  # config key -> reason
        try:
            from peerlib import slepc

            slepc.versions()
            self.slepc = slepc
        except ImportError as e:
            print(f"slepc4py not available ({e}): SLEPc skipped", file=sys.stderr)
            self.slepc = None
        self.umfpack = suitesparse.available()

    def configs(self):
        keys = [("ours", None)]
        for name in arpack.CONFIGS:
            if name == "umfpack" and not self.umfpack:
                continue
            if name.endswith("_amd") and not self.umfpack:
                continue  # AMD comes from SuiteSparse too
            keys.append(("arpack", name))
        if self.slepc:
            keys += [("slepc", name) for name in self.slepc.CONFIGS]
        return keys


def run_one(sess, kind, name, ctx):
    a, e, sig, nev, ncv, tol, d = (ctx[k] for k in ["a", "e", "sigma", "nev", "ncv", "tol", "dir"])
    try:
        if kind == "ours":
            return ours_round(sess.args.bench, d, nev)
        if kind == "arpack":
            # in a child process with a time limit: SuperLU cannot be interrupted
            limit = (sess.args.naive_timeout if arpack.CONFIGS[name][2]
                     else sess.args.config_timeout)
            status, value = common.with_timeout(
                arpack.run_named, (ctx["cache"], name, sig, nev, ncv, tol), limit
            )
            if status == "timeout":
                return {"status": "timeout", "at_least": limit}
            if status == "error":
                return {"status": "error", "error": value}
            return value
        return sess.slepc.run(ctx["A"], ctx["B"], sig, nev, ncv, tol, name)
    except Exception as ex:  # recorded, never hidden
        return {"status": "error", "error": f"{type(ex).__name__}: {ex}"}


def is_naive(sess, kind, name):
    if kind == "arpack":
        return arpack.CONFIGS[name][2]
    if kind == "slepc":
        return sess.slepc.CONFIGS[name][3]
    return False


def measure_pencil(sess, d, meta):
    args = sess.args
    a = scipy.io.mmread(os.path.join(d, "A.mtx")).tocsc()
    e = scipy.io.mmread(os.path.join(d, "E.mtx")).tocsc()
    ctx = {"a": a, "e": e, "dir": d, "sigma": meta["shift"], "nev": meta["nev"],
           "ncv": meta["ncv"], "tol": meta["tol"]}
    if sess.slepc:
        ctx["A"], ctx["B"] = sess.slepc.matrices(a, e)
    os.makedirs(args.cache, exist_ok=True)
    ctx["cache"] = os.path.join(args.cache, os.path.basename(d))
    scipy.sparse.save_npz(ctx["cache"] + "_A.npz", a)
    scipy.sparse.save_npz(ctx["cache"] + "_E.npz", e)
    order = meta["order"]
    keys = [k for k in sess.configs() if k not in sess.skip]
    runs = {k: [] for k in keys}
    done = set()
    load = [load_average()]
    for rnd in range(args.rounds):
        for k in keys:
            if k in done:
                continue
            r = run_one(sess, k[0], k[1], ctx)
            runs[k].append(r)
            print(f"  order {order} round {rnd + 1} {k[0]:6s} {k[1] or '':34s} "
                  f"{r.get('total', r.get('status')):}", file=sys.stderr, flush=True)
            if "total" not in r:
                done.add(k)  # a timeout or an error is not repeated
        if rnd == 0:
            best = {}
            for k in keys:
                r = runs[k][0]
                if "total" in r and not is_naive(sess, *k):
                    best[k[0]] = min(best.get(k[0], np.inf), r["total"])
            for k in keys:
                r = runs[k][0]
                t = r.get("total")
                if t is not None and t > SLOW_SECONDS and t > SLOW_FACTOR * best.get(k[0], np.inf):
                    done.add(k)
                if r.get("fallback"):
                    done.add(k)
        load.append(load_average())
    return ctx, keys, runs, load


def pencil_row(sess, d, meta):
    args = sess.args
    order, nev = meta["order"], meta["nev"]
    t0 = now()
    ctx, keys, runs, load = measure_pencil(sess, d, meta)
    ours_runs = runs[("ours", None)]
    ours = summarise(ours_runs, nev)
    ours["lower_bound"] = median([r["lower_bound"] for r in ours_runs])
    ours["solve_one"] = median([r["solve_one"] for r in ours_runs])
    # our values of the last round, so that the agreement can be rechecked from the file
    ours["eigenvalues"] = ours_runs[-1]["eigenvalues"]
    mine = [complex(*v) for v in ours_runs[-1]["eigenvalues"]]
    fr = [complex(*v) for v in meta["ours_free_rotation"]]
    row = {
        "elements_per_blade": meta["elements_per_blade"],
        "order": order,
        "nnz_a": meta["nnz_a"],
        "nnz_e": meta.get("nnz_e"),
        "shift": meta["shift"],
        "nev": nev,
        "ncv": meta["ncv"],
        "tol": meta["tol"],
        "rounds": args.rounds,
        "load_average_during": load,
        "ours": ours,
        "ours_krylov_schur": ours["total"],
        "ours_lower_bound_faer": ours["lower_bound"],
        "ours_factorization_faer": ours["factorization"],
        "ours_solve_faer": ours["solve_one"],
    }
    nnz_m = (ctx["a"] - meta["shift"] * ctx["e"]).tocsc()
    nnz_m.eliminate_zeros()
    row["nnz_a_minus_sigma_e"] = int(nnz_m.nnz)
    umf_report = sess.slepc.umfpack_report(ctx["a"], ctx["e"], meta["shift"]) if sess.slepc else {}
    configs = {"arpack": {}, "slepc": {}}
    for k in keys:
        kind, name = k
        if kind == "ours":
            continue
        rs = runs[k]
        s = summarise(rs, nev)
        last = rs[-1]
        s["naive"] = is_naive(sess, kind, name)
        if "total" not in last:
            s["status"] = last.get("status", "error")
            for f in ["at_least", "error"]:
                if f in last:
                    s[f] = last[f]
        else:
            vals = [complex(*v) for v in last["eigenvalues"]]
            s["eigenvalues"] = last["eigenvalues"]
            s["agreement"] = agreement(mine, vals)
            s["agreement_free_rotation"] = agreement(fr, vals)
            if last["converged"] < nev:
                s["status"] = "not converged"
            elif s["agreement"] > AGREEMENT_LIMIT:
                s["status"] = "other eigenvalues"
            else:
                s["status"] = "ok"
            # the ratio to ours within each round (same load), then the median
            per_round = [r["total"] / o["total"] for r, o in zip(rs, ours_runs) if "total" in r]
            s["over_ours_per_round"] = per_round
            s["over_ours_per_round_median"] = median(per_round)
            if kind == "slepc" and name.startswith("umfpack"):
                s.update({f"{x}": v for x, v in umf_report.items()})
                s["fill_source"] = "UMFPACK's own report (print level 2) of the same LU"
        if "fill" in s:
            s["fill_over_nnz"] = s["fill"] / row["nnz_a_minus_sigma_e"]
        configs[kind][name] = s
    for k, reason in sess.skip.items():
        configs[k[0]][k[1]] = {"status": "skipped", "reason": reason,
                               "naive": is_naive(sess, *k)}
    row["agreement_limit"] = AGREEMENT_LIMIT
    row["configurations"] = configs
    best_of(row, configs)
    lower_bounds(row, configs)
    dense(row, ctx, fr, meta, args)
    # what carries over to the larger pencils
    for kind, cs in configs.items():
        for name, s in cs.items():
            if s.get("status") == "timeout":
                sess.skip[(kind, name)] = (
                    f"did not finish within {s['at_least']:.0f} s at order {order}")
            elif s.get("fallback"):
                sess.skip[(kind, name)] = (
                    f"not available in this build: {s['fallback']} (INFOG(7), order {order})")
    row["seconds_for_this_pencil"] = now() - t0
    return row


def best_of(row, configs):
    ours = row["ours_krylov_schur"]
    for kind in ["arpack", "slepc"]:
        # a MUMPS request that fell back (INFOG(7)) repeats another configuration
        ok = {n: s for n, s in configs[kind].items()
              if s.get("status") == "ok" and not s.get("fallback")}
        good = {n: s for n, s in ok.items() if not s["naive"]}
        if ok:
            # every tried configuration competes, the naive ones too
            name, s = min(ok.items(), key=lambda x: x[1]["total"])
            row[f"{kind}_best"] = s["total"]
            row[f"{kind}_best_config"] = name
            row[f"{kind}_best_over_ours"] = s["total"] / ours
            row[f"{kind}_best_over_ours_per_round_median"] = s["over_ours_per_round_median"]
            row[f"{kind}_best_agreement"] = s["agreement"]
            row[f"{kind}_best_agreement_free_rotation"] = s["agreement_free_rotation"]
            row[f"{kind}_best_is_naive"] = s["naive"]
        if good:
            row[f"{kind}_best_expert_config"] = min(good.items(), key=lambda x: x[1]["total"])[0]
        naive = [(n, s) for n, s in configs[kind].items() if s["naive"]]
        if naive:
            n, s = naive[0]
            row[f"naive_{kind}_config"] = n
            if s.get("status") == "ok":
                row[f"naive_{kind}"] = s["total"]
                row[f"naive_{kind}_over_ours"] = s["total"] / ours
            elif s.get("status") == "timeout":
                row[f"naive_{kind}_at_least"] = s["at_least"]
                row[f"naive_{kind}_over_ours_at_least"] = s["at_least"] / ours
            else:
                row[f"naive_{kind}_status"] = s.get("reason") or s.get("status")


def lower_bounds(row, configs):
    """Per library: factorization + 2·nev solves of its best configuration (and of
    the naive one), from the same runs."""
    groups = {
        "superlu": ("arpack", lambda n: n.startswith("superlu")),
        "umfpack_ctypes": ("arpack", lambda n: n.startswith("umfpack")),
        "mumps": ("slepc", lambda n: n.startswith("mumps")),
        "umfpack_petsc": ("slepc", lambda n: n.startswith("umfpack")),
    }
    out = {}
    for lib, (kind, sel) in groups.items():
        cs = {n: s for n, s in configs[kind].items()
              if sel(n) and s.get("status") == "ok" and "lower_bound" in s
              and not s.get("fallback")}
        good = {n: s for n, s in cs.items() if not s["naive"]}
        if good:
            n, s = min(good.items(), key=lambda x: x[1]["lower_bound"])
            out[lib] = {"config": n, "seconds": s["lower_bound"],
                        "factorization": s["factorization"], "solve_mean": s["solve_mean"],
                        "fill": s.get("fill")}
        naive = {n: s for n, s in cs.items() if s["naive"]}
        for n, s in naive.items():
            out[f"{lib}_naive"] = {"config": n, "seconds": s["lower_bound"],
                                   "factorization": s["factorization"],
                                   "solve_mean": s["solve_mean"], "fill": s.get("fill")}
    row["lower_bounds"] = out
    if out:
        lib, best = min(((k, v) for k, v in out.items() if not k.endswith("_naive")),
                        key=lambda kv: kv[1]["seconds"], default=(None, None))
        if best:
            row["best_peer_lower_bound"] = best["seconds"]
            row["best_peer_lower_bound_library"] = lib
            row["ours_lower_bound_over_best_peer_lower_bound"] = (
                row["ours_lower_bound_faer"] / best["seconds"])
    row["ours_over_lower_bound_faer"] = row["ours_krylov_schur"] / row["ours_lower_bound_faer"]


def dense(row, ctx, fr, meta, args):
    scaling = {}
    if os.path.exists(args.scaling):
        for c in json.load(open(args.scaling))["cases"]:
            scaling[c["elements_per_blade"]] = c
    s = scaling.get(meta["elements_per_blade"])
    if s and s.get("dense"):
        # our dense path is timed by the bench run (bench/scaling.json)
        row["ours_dense_eigen"] = s["dense"]["eigen"]
    if meta["order"] <= args.dense_max_order:
        ad, ed = ctx["a"].toarray(), ctx["e"].toarray()
        times, w = [], None
        for _ in range(min(args.rounds, 2)):
            t = now()
            w = scipy.linalg.eig(ad, ed, right=False)
            times.append(now() - t)
        w = w[np.isfinite(w) & (np.abs(w) < 1e8)]
        row["scipy_eig_lapack"] = median(times)
        row["scipy_eig_agreement_free_rotation"] = agreement(fr, w)
        if "ours_dense_eigen" in row:
            row["ours_dense_over_lapack"] = row["ours_dense_eigen"] / row["scipy_eig_lapack"]


def describe(sess):
    out = {"arpack": {n: {"configuration": c[1], "naive": c[2]} for n, c in arpack.CONFIGS.items()}}
    if sess.slepc:
        out["slepc"] = {n: {"configuration": c[2], "naive": c[3]}
                        for n, c in sess.slepc.CONFIGS.items()}
    return out


def uptime():
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return None


def main():
    args = parse_args()
    sess = Session(args)
    dirs = sorted(glob.glob(os.path.join(args.pencils, "rotor_*")),
                  key=lambda d: int(d.rsplit("_", 1)[1]))
    only = {int(x) for x in args.elements.split(",") if x.strip()}
    try:
        nproc = int(subprocess.run(["nproc"], capture_output=True, text=True).stdout)
    except (OSError, ValueError):
        nproc = None
    out = {
        "description": "rotorfrm Krylov-Schur vs ARPACK (SciPy eigs on (A - sigma E)^-1 E) and "
        "SLEPc Krylov-Schur (shift-and-invert), each peer in several configurations, on the "
        "same pencils with the same shift, nev, ncv and tolerance; medians of interleaved "
        "rounds [s]; *_over_ours > 1 means ours is faster; the peer's best configuration "
        "is the one with the smallest median total among all that converged to the same "
        "eigenvalues as ours (agreement_limit)",
        "shared_machine": "absolute times were taken on a shared machine (other jobs were "
        "compiling; see load_average_*); every configuration runs once per round, ours "
        "first, so the ratios compare runs under the same load",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "umfpack": "SuiteSparse 5.12 (Debian libumfpack5) through ctypes" if sess.umfpack else None,
        "cpus": os.cpu_count(),
        "nproc": nproc,
        "openblas_num_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
        "niceness": os.nice(0),
        "rounds": args.rounds,
        "uptime_start": uptime(),
        "load_average_start": load_average(),
        "command": "bash bench/peers.sh",
        "configurations": describe(sess),
        "pencils": [],
    }
    if sess.slepc:
        out.update(sess.slepc.versions())
    for d in dirs:
        meta = json.load(open(os.path.join(d, "meta.json")))
        if only and meta["elements_per_blade"] not in only:
            continue
        print(f"pencil {d}: order {meta['order']}", file=sys.stderr, flush=True)
        row = pencil_row(sess, d, meta)
        out["pencils"].append(row)
        out["uptime_end"] = uptime()
        out["load_average_end"] = load_average()
        with open(args.out, "w") as f:  # after every pencil: a long run keeps what it has
            json.dump(out, f, indent=1)
            f.write("\n")
        summary = {k: row.get(k) for k in ["order", "ours_krylov_schur", "arpack_best",
                                           "arpack_best_config", "slepc_best",
                                           "slepc_best_config", "naive_arpack", "naive_slepc"]}
        print(json.dumps(summary), file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
