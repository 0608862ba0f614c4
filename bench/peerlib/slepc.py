"""SLEPc Krylov–Schur (slepc4py, Debian python3-slepc4py-real) with spectral
transformation shift-and-invert at σ, direct LU through PETSc: the same pencil,
σ, nev, ncv and tolerance as ours. The configurations differ in the LU package
and its ordering; each run records what the package really used (MUMPS INFOG(7),
the factor size INFOG(29); UMFPACK's own report).

Why the default is slow here: Debian's MUMPS 5.5 is built with PORD only (no METIS
or SCOTCH), and under the automatic choice ICNTL(7) = 7 it picks PORD, whose
factors of these pencils are many times larger than with AMD-type orderings
(requests for METIS or SCOTCH fall back to PORD too: INFOG(7) = 4)."""

import os
import sys
import tempfile

from .common import now

# MUMPS ICNTL(7) / INFOG(7) codes
MUMPS_ORDERINGS = {0: "AMD", 1: "user", 2: "AMF", 3: "SCOTCH", 4: "PORD", 5: "METIS",
                   6: "QAMD", 7: "automatic"}

# name -> (solver type, options on the ST's prefix, description, naive?, requested ICNTL(7))
CONFIGS = {
    "mumps_automatic": ("mumps", {}, "-st_pc_factor_mat_solver_type mumps with MUMPS's "
                        "default ordering choice (ICNTL(7) = 7, automatic)", True, None),
    "mumps_amd": ("mumps", {"mat_mumps_icntl_7": "0"},
                  "-st_pc_factor_mat_solver_type mumps -st_mat_mumps_icntl_7 0 (AMD)", False, 0),
    "mumps_amf": ("mumps", {"mat_mumps_icntl_7": "2"},
                  "-st_pc_factor_mat_solver_type mumps -st_mat_mumps_icntl_7 2 (AMF)", False, 2),
    "mumps_qamd": ("mumps", {"mat_mumps_icntl_7": "6"},
                   "-st_pc_factor_mat_solver_type mumps -st_mat_mumps_icntl_7 6 (QAMD)", False, 6),
    "mumps_metis": ("mumps", {"mat_mumps_icntl_7": "5"},
                    "-st_pc_factor_mat_solver_type mumps -st_mat_mumps_icntl_7 5 (METIS)", False, 5),
    "mumps_scotch": ("mumps", {"mat_mumps_icntl_7": "3"},
                     "-st_pc_factor_mat_solver_type mumps -st_mat_mumps_icntl_7 3 (SCOTCH)", False, 3),
    "umfpack": ("umfpack", {}, "-st_pc_factor_mat_solver_type umfpack (UMFPACK's default "
                "strategy and ordering; PETSc sets IRSTEP = 0)", False, None),
    "umfpack_refined": ("umfpack", {"mat_umfpack_irstep": "2"},
                        "-st_pc_factor_mat_solver_type umfpack -st_mat_umfpack_irstep 2 "
                        "(UMFPACK's own default of up to two refinement steps per solve)",
                        False, None),
}

_PETSc = None
_SLEPc = None


def _init():
    global _PETSc, _SLEPc
    if _PETSc is None:
        from petsc4py import PETSc
        from slepc4py import SLEPc

        PETSc.Log.begin()  # the MatSolve / factorization event counters below
        _PETSc, _SLEPc = PETSc, SLEPc
    return _PETSc, _SLEPc


def versions():
    PETSc, _ = _init()
    import slepc4py

    return {"petsc": ".".join(map(str, PETSc.Sys.getVersion())), "slepc4py": slepc4py.__version__}


def matrices(a, e):
    """PETSc AIJ copies of A and E (made once per pencil, outside the timings)."""
    PETSc, _ = _init()

    def mat(m):
        m = m.tocsr()
        m.sort_indices()
        return PETSc.Mat().createAIJ(size=m.shape, csr=(m.indptr, m.indices, m.data))

    return mat(a), mat(e)


def _events():
    PETSc, _ = _init()
    names = ["MatSolve", "MatLUFactorSym", "MatLUFactorNum"]
    return {n: dict(PETSc.Log.Event(n).getPerfInfo()) for n in names}


_counter = [0]


def run(A, B, sigma, nev, ncv, tol, name):
    """One EPSSetUp + EPSSolve with configuration `name`; times [s] from the setup
    (which forms A − σE and factors it) to the converged eigenvalues."""
    PETSc, SLEPc = _init()
    solver, opts, _, _, requested = CONFIGS[name]
    _counter[0] += 1
    prefix = f"r{_counter[0]}_"
    o = PETSc.Options()
    for k, v in opts.items():
        o[f"{prefix}st_{k}"] = v
    eps = SLEPc.EPS().create()
    eps.setOptionsPrefix(prefix)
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
    pc.setFactorSolverType(solver)
    eps.setFromOptions()
    before = _events()
    t0 = now()
    eps.setUp()
    t_setup = now() - t0
    eps.solve()
    total = now() - t0
    after = _events()
    d = {k: (after[k]["count"] - before[k]["count"], after[k]["time"] - before[k]["time"])
         for k in after}
    k = eps.getConverged()
    vals = [eps.getEigenvalue(i) for i in range(k)]
    out = {
        "total": total,
        "factorization": t_setup,
        "lu_factor_events": d["MatLUFactorSym"][1] + d["MatLUFactorNum"][1],
        "solve_total": d["MatSolve"][1],
        "solves": int(d["MatSolve"][0]),
        "iterations": int(eps.getIterationNumber()),
        "converged": int(k),
        "eigenvalues": [[float(complex(v).real), float(complex(v).imag)] for v in vals],
        "solver": pc.getFactorSolverType(),
    }
    if solver == "mumps":
        f = pc.getFactorMatrix()
        used = int(f.getMumpsInfog(7))
        out["mumps_infog7"] = used
        out["mumps_icntl7_requested"] = 7 if requested is None else requested
        out["ordering_used"] = f"MUMPS {MUMPS_ORDERINGS.get(used, used)} (INFOG(7) = {used})"
        out["fill"] = int(f.getMumpsInfog(29))
        out["fill_estimate_infog20"] = int(f.getMumpsInfog(20))
        if requested is not None and used != requested:
            out["fallback"] = (f"requested ICNTL(7) = {requested} "
                               f"({MUMPS_ORDERINGS[requested]}), MUMPS used "
                               f"{MUMPS_ORDERINGS.get(used, used)}")
    eps.destroy()
    for key in opts:
        o.delValue(f"{prefix}st_{key}")
    return out


def umfpack_report(a, e, sigma):
    """UMFPACK's own report (print level 2) of one PETSc LU of A − σE and one solve,
    captured from the C stdout: nnz(L + U) (the 'nz in L+U (incl diagonal)' actual
    count), the strategy and ordering used. Not timed; the same matrix, package
    and options as the `umfpack` runs."""
    PETSc, _ = _init()
    m = (a - sigma * e).tocsr()
    m.sort_indices()
    M = PETSc.Mat().createAIJ(size=m.shape, csr=(m.indptr, m.indices, m.data))
    o = PETSc.Options()
    o["umfprobe_mat_umfpack_prl"] = "2"
    ksp = PETSc.KSP().create()
    ksp.setOptionsPrefix("umfprobe_")
    ksp.setOperators(M)
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("umfpack")
    ksp.setFromOptions()
    b = M.createVecLeft()
    b.set(1.0)
    x = M.createVecRight()
    sys.stdout.flush()
    saved = os.dup(1)
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 1)
        try:
            ksp.setUp()
            ksp.solve(b, x)
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
        tmp.seek(0)
        text = tmp.read().decode(errors="replace")
    o.delValue("umfprobe_mat_umfpack_prl")
    ksp.destroy()
    M.destroy()
    out = {}
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("nz in L+U (incl diagonal)"):
            out["fill"] = int(s.split()[-2])  # columns: upper bound, actual, %
        elif s.startswith("strategy used:"):
            out["strategy_used"] = s.split(":", 1)[1].strip()
        elif s.startswith("ordering used:"):
            out["ordering_used"] = "UMFPACK " + s.split(":", 1)[1].strip()
    return out
