#!/usr/bin/env python3
"""Side-by-side timing of rotorfrm's eigensolvers against peers on the same pencils.

The pencils (A, E) of Eq. (12) are written by the bench binary
(`cargo run --release --bin bench -- --export target/pencils`) as MatrixMarket
files, with the shift, nev and tolerance used by rotorfrm and rotorfrm's own
timings of `krylov_schur` on exactly those matrices (meta.json). For each pencil
this script times, median of `--repeats` runs:

* SciPy `scipy.sparse.linalg.eigs` (ARPACK) on the shift-and-invert operator
  (A - sigma E)^-1 E, with SuperLU (`splu`) factoring A - sigma E once -- the same
  operator, shift, number of eigenvalues and tolerance as ours;
* SLEPc Krylov-Schur (slepc4py, Debian python3-slepc4py-real), ST sinvert with
  shift sigma, direct LU (MUMPS if PETSc has it, else PETSc's own sparse LU);
* `scipy.linalg.eig(A, E)` (LAPACK QZ) for the small pencils, against our dense
  path (timed by the bench binary, bench/scaling.json);

and checks that the eigenvalues agree with ours. It also times the "one
factorization + 2 nev solves" lower bound with SuperLU for reference (ours, with
faer, is in bench/scaling.json). Results: bench/peers.json.

Usage: bash bench/peers.sh   (installs the Debian packages, exports, runs this)
       python3 bench/peers.py [--pencils target/pencils] [--out bench/peers.json]
                              [--repeats 3] [--dense-max-order 1300]
"""

import argparse
import glob
import json
import os
import platform
import statistics
import subprocess
import sys
import time

import numpy as np
import scipy
import scipy.io
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg as spla


def median_time(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), times, out


def _child(q, fn):
    q.put(fn())


def with_timeout(fn, seconds):
    """fn() in a forked process; None if it does not finish within `seconds`
    (SuperLU cannot be interrupted from Python)."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_child, args=(q, fn))
    p.start()
    p.join(seconds)
    if p.is_alive():
        p.terminate()
        p.join()
        return None
    return q.get() if not q.empty() else None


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


def arpack(a, e, sigma, nev, tol, ncv):
    n = a.shape[0]
    lu = spla.splu((a - sigma * e).tocsc())
    op = spla.LinearOperator((n, n), matvec=lambda x: lu.solve(e @ x), dtype=float)
    theta = spla.eigs(op, k=nev, which="LM", tol=tol, ncv=ncv, return_eigenvectors=False)
    return sigma + 1.0 / theta


def lower_bound(a, e, sigma, nev):
    lu = spla.splu((a - sigma * e).tocsc())
    x = np.ones(a.shape[0])
    for _ in range(2 * nev):
        x = lu.solve(e @ x)
        x /= np.linalg.norm(x)
    return x


def slepc(a, e, sigma, nev, tol, ncv):
    from petsc4py import PETSc
    from slepc4py import SLEPc

    def mat(m):
        m = m.tocsr()
        return PETSc.Mat().createAIJ(size=m.shape, csr=(m.indptr, m.indices, m.data))

    A, B = mat(a), mat(e)
    eps = SLEPc.EPS().create()
    eps.setOperators(A, B)
    eps.setProblemType(SLEPc.EPS.ProblemType.GNHEP)
    eps.setType(SLEPc.EPS.Type.KRYLOVSCHUR)
    eps.setDimensions(nev=nev, ncv=ncv)
    eps.setTolerances(tol=tol, max_it=1000)
    eps.setTarget(sigma)
    eps.setWhichEigenpairs(SLEPc.EPS.Which.TARGET_MAGNITUDE)
    st = eps.getST()
    st.setType(SLEPc.ST.Type.SINVERT)
    st.setShift(sigma)
    ksp = st.getKSP()
    ksp.setType("preonly")
    pc = ksp.getPC()
    pc.setType("lu")
    try:
        pc.setFactorSolverType("mumps")
    except Exception:
        pass
    eps.solve()
    k = eps.getConverged()
    vals = [eps.getEigenvalue(i) for i in range(k)]
    solver = pc.getFactorSolverType()
    eps.destroy()
    A.destroy()
    B.destroy()
    return np.array(vals), solver


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pencils", default="target/pencils")
    ap.add_argument("--out", default="bench/peers.json")
    ap.add_argument("--scaling", default="bench/scaling.json")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--bench", default="target/release/bench")
    ap.add_argument("--arpack-timeout", type=float, default=600.0)
    ap.add_argument("--dense-max-order", type=int, default=1300)
    ap.add_argument("--elements", default="", help="comma list, default: all exported")
    ap.add_argument("--timeout-order", type=int, default=0,
                    help="skip ARPACK/SuperLU above this order (0: never)")
    args = ap.parse_args()

    scaling = {}
    if os.path.exists(args.scaling):
        for c in json.load(open(args.scaling))["cases"]:
            scaling[c["elements_per_blade"]] = c

    try:
        import slepc4py  # noqa: F401

        have_slepc = True
    except ImportError:
        have_slepc = False
        print("slepc4py not available: SLEPc column skipped", file=sys.stderr)

    rows = []
    dirs = sorted(
        glob.glob(os.path.join(args.pencils, "rotor_*")),
        key=lambda d: int(d.rsplit("_", 1)[1]),
    )
    only = {int(x) for x in args.elements.split(",") if x.strip()}
    for d in dirs:
        meta = json.load(open(os.path.join(d, "meta.json")))
        el = meta["elements_per_blade"]
        if only and el not in only:
            continue
        a = scipy.io.mmread(os.path.join(d, "A.mtx")).tocsc()
        e = scipy.io.mmread(os.path.join(d, "E.mtx")).tocsc()
        sigma, nev, tol, ncv = meta["shift"], meta["nev"], meta["tol"], meta["ncv"]
        fr = [complex(v[0], v[1]) for v in meta["ours_free_rotation"]]
        row = {
            "elements_per_blade": el,
            "order": meta["order"],
            "nnz_a": meta["nnz_a"],
            "shift": sigma,
            "nev": nev,
            "ncv": ncv,
            "tol": tol,
        }
        # ours, in the same run: the bench binary on the same files
        mine = json.loads(
            subprocess.run(
                [args.bench, "--solve-pencil", d, "--repeats", str(args.repeats)],
                check=True,
                capture_output=True,
                text=True,
            ).stdout
        )
        ours = [complex(v[0], v[1]) for v in mine["eigenvalues"]]
        row["ours_krylov_schur"] = mine["krylov_schur"]
        row["ours_operator_applications"] = mine["operator_applications"]
        row["ours_lower_bound_faer"] = mine["lower_bound"]
        row["ours_factorization_faer"] = mine["factorization"]
        row["ours_solve_faer"] = mine["solve"]
        s = scaling.get(el)
        if s and s.get("dense"):
            # our dense path is timed by the bench run (bench/scaling.json)
            row["ours_dense_eigen"] = s["dense"]["eigen"]
        if not args.timeout_order or meta["order"] <= args.timeout_order:
            # SuperLU fills in the dense hub rows: minutes at 1000 elements, run once
            # in a child process with a time limit
            reps = 1 if meta["order"] > 20000 else args.repeats
            row["arpack_repeats"] = reps
            res = with_timeout(
                lambda: median_time(lambda: arpack(a, e, sigma, nev, tol, ncv), reps),
                args.arpack_timeout,
            )
            if res is None:
                row["arpack_superlu"] = None
                row["arpack_superlu_at_least"] = args.arpack_timeout
            else:
                t, _, vals = res
                row["arpack_superlu"] = t
                row["arpack_agreement"] = agreement(ours, vals)
                row["arpack_agreement_free_rotation"] = agreement(fr, vals)
                t, _, _ = median_time(lambda: lower_bound(a, e, sigma, nev), reps)
                row["lower_bound_superlu"] = t
        if have_slepc:
            t, _, (vals, solver) = median_time(
                lambda: slepc(a, e, sigma, nev, tol, ncv), args.repeats
            )
            row["slepc_krylov_schur"] = t
            row["slepc_lu"] = solver
            row["slepc_agreement"] = agreement(ours, vals)
            row["slepc_agreement_free_rotation"] = agreement(fr, vals)
        if meta["order"] <= args.dense_max_order:
            ad, ed = a.toarray(), e.toarray()
            t, _, w = median_time(
                lambda: scipy.linalg.eig(ad, ed, right=False), min(args.repeats, 2)
            )
            w = w[np.isfinite(w) & (np.abs(w) < 1e8)]
            row["scipy_eig_lapack"] = t
            row["scipy_eig_agreement_free_rotation"] = agreement(fr, w)
        for peer in ["arpack_superlu", "slepc_krylov_schur"]:
            if row.get(peer):
                row[f"{peer}_over_ours"] = row[peer] / row["ours_krylov_schur"]
        if "ours_lower_bound_faer" in row:
            row["ours_over_lower_bound_faer"] = (
                row["ours_krylov_schur"] / row["ours_lower_bound_faer"]
            )
        if "scipy_eig_lapack" in row and "ours_dense_eigen" in row:
            row["ours_dense_over_lapack"] = row["ours_dense_eigen"] / row["scipy_eig_lapack"]
        print(json.dumps(row), file=sys.stderr)
        rows.append(row)

    out = {
        "description": "rotorfrm Krylov-Schur vs ARPACK (SciPy eigs + SuperLU) vs SLEPc "
        "Krylov-Schur on the same pencils, same shift, nev, ncv and tolerance; "
        "medians of repeated runs [s]; *_over_ours > 1 means ours is faster",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "cpus": os.cpu_count(),
        "repeats": args.repeats,
        "command": "bash bench/peers.sh",
        "pencils": rows,
    }
    if have_slepc:
        import slepc4py

        out["slepc4py"] = slepc4py.__version__
    with open(args.out, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
