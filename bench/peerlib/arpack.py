"""ARPACK through SciPy (`scipy.sparse.linalg`) on the shift-and-invert operator
OP = (A − σE)⁻¹E, whose largest Ritz values θ give λ = σ + 1/θ: the same operator,
shift, nev, ncv and tolerance as ours. `A − σE` is factored once per run, by one
of the factorizations below (each a function `m -> (solve, facts)`).

Why the SciPy default is slow on these pencils: A − σE has a tiny −σ diagonal in
the velocity block and zero diagonals in the multiplier rows; `splu` with COLAMD
and `diag_pivot_thresh = 1.0` (partial pivoting) then pivots off the diagonal
and fills in 40–130× more than a symmetric ordering of a matched matrix."""

import numpy as np
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import maximum_bipartite_matching, min_weight_full_bipartite_matching

from . import suitesparse
from .common import SolveCounter, now


def _fill(lu, n):
    """nnz(L + U) of a SuperLU factor (L's unit diagonal counted once)."""
    return int(lu.L.nnz + lu.U.nnz - n)


def structural_matching(m):
    """Row permutation `rows` with a structurally non-zero diagonal of m[rows, :]
    (Hopcroft–Karp, `scipy.sparse.csgraph.maximum_bipartite_matching`)."""
    n = m.shape[0]
    col_of_row = maximum_bipartite_matching(m.tocsr(), perm_type="column")
    if np.any(col_of_row < 0):
        raise RuntimeError("A - sigma E is structurally singular")
    rows = np.empty(n, dtype=np.int64)
    rows[col_of_row] = np.arange(n)
    return rows


def max_product_matching(m):
    """Row permutation maximising the product of the diagonal moduli of m[rows, :]
    (the MC64 job-5 criterion without its scaling): a minimum-weight perfect
    matching with weights log(max_i |a_ij|) − log|a_ij| + 1 (≥ 1, so no weight is
    an implicit zero), `scipy.sparse.csgraph.min_weight_full_bipartite_matching`."""
    n = m.shape[0]
    c = abs(m).tocsc()
    c.eliminate_zeros()
    c.sort_indices()
    colmax = np.maximum.reduceat(c.data, c.indptr[:-1])
    cols = np.repeat(np.arange(n), np.diff(c.indptr))
    w = c.copy()
    w.data = np.log(colmax[cols]) - np.log(c.data) + 1.0
    r, col = min_weight_full_bipartite_matching(w)
    rows = np.empty(n, dtype=np.int64)
    rows[col] = r
    return rows


def superlu_default(m):
    """SciPy's defaults: `splu(m)` (COLAMD, diag_pivot_thresh = 1.0)."""
    lu = spla.splu(m)
    return lu.solve, {"fill": _fill(lu, m.shape[0]), "ordering_used": "COLAMD (SuperLU)"}


def _superlu_symmetric(m, rows, ordering):
    """splu of the row-matched, symmetrically permuted matrix, with SuperLU's
    symmetric mode (diagonal pivots preferred) and threshold 0.1."""
    pm = m[rows, :].tocsc()
    n = m.shape[0]
    if ordering == "AMD":
        p = suitesparse.amd_order(pm)
        mat = pm[p, :][:, p].tocsc()
        lu = spla.splu(mat, permc_spec="NATURAL", diag_pivot_thresh=0.1,
                       options=dict(SymmetricMode=True))

        def solve(b):
            y = lu.solve(b[rows][p])
            x = np.empty_like(y)
            x[p] = y
            return x
    else:
        lu = spla.splu(pm, permc_spec=ordering, diag_pivot_thresh=0.1,
                       options=dict(SymmetricMode=True))

        def solve(b):
            return lu.solve(b[rows])
    return solve, {"fill": _fill(lu, n)}


def superlu_structural_amd(m):
    solve, f = _superlu_symmetric(m, structural_matching(m), "AMD")
    f["ordering_used"] = "structural row matching, then AMD on P + Pᵀ (SuiteSparse AMD)"
    return solve, f


def superlu_max_product_amd(m):
    solve, f = _superlu_symmetric(m, max_product_matching(m), "AMD")
    f["ordering_used"] = "max-product row matching, then AMD on P + Pᵀ (SuiteSparse AMD)"
    return solve, f


def superlu_max_product_mmd(m):
    solve, f = _superlu_symmetric(m, max_product_matching(m), "MMD_AT_PLUS_A")
    f["ordering_used"] = "max-product row matching, then SuperLU MMD on P + Pᵀ"
    return solve, f


def umfpack_irstep0(m):
    """UMFPACK with its default strategy and ordering, no iterative refinement in
    the solves (IRSTEP 0, as PETSc's UMFPACK interface sets it: the default two
    refinement steps cost a residual each and make every solve 10–20× slower)."""
    lu = suitesparse.Umfpack(m, irstep=0)
    return lu.solve, {
        "fill": lu.fill,
        "ordering_used": f"UMFPACK {lu.strategy_used} strategy, {lu.ordering_used} ordering",
    }


def umfpack_refined(m):
    """UMFPACK with all its defaults, including up to two steps of iterative
    refinement in every solve (IRSTEP 2)."""
    lu = suitesparse.Umfpack(m)
    return lu.solve, {
        "fill": lu.fill,
        "ordering_used": f"UMFPACK {lu.strategy_used} strategy, {lu.ordering_used} ordering",
    }


def _eigs(op, n, nev, ncv, tol):
    """ARPACK dnaupd/dneupd as `scipy.sparse.linalg.eigs(op, k=nev, which="LM",
    ncv=ncv, tol=tol, return_eigenvectors=False)` does it, keeping ARPACK's
    iteration count (iparam[2]) and number of OP applications (iparam[8])."""
    try:
        from scipy.sparse.linalg._eigen.arpack import arpack as _ar

        params = _ar._UnsymmetricArpackParams(n, nev, "d", op, 1, None, None, None, ncv,
                                              None, n * 10, "LM", tol)
        while not params.converged:
            params.iterate()
        theta = params.extract(False)
        return theta, int(params.iparam[2]), int(params.iparam[8])
    except (ImportError, AttributeError, TypeError):
        lin = spla.LinearOperator((n, n), matvec=op, dtype=float)
        theta = spla.eigs(lin, k=nev, which="LM", tol=tol, ncv=ncv, return_eigenvectors=False)
        return theta, None, None


def run(a, e, sigma, nev, ncv, tol, factor):
    """One ARPACK solve with the factorization `factor`; times [s] from the formation
    of A − σE to the eigenvalues."""
    n = a.shape[0]
    t0 = now()
    m = (a - sigma * e).tocsc()
    solve, facts = factor(m)
    t_fact = now() - t0
    counter = SolveCounter(solve)
    theta, iterations, numop = _eigs(lambda x: counter(e @ x), n, nev, ncv, tol)
    total = now() - t0
    vals = sigma + 1.0 / np.asarray(theta)
    return {
        "total": total,
        "factorization": t_fact,
        "solve_total": counter.time,
        "solves": counter.count,
        "iterations": iterations,
        "operator_applications": numop,
        "converged": int(len(vals)),
        "eigenvalues": [[float(v.real), float(v.imag)] for v in vals],
        **facts,
    }


# name -> (function, human-readable configuration, naive?)
CONFIGS = {
    "superlu_colamd_default": (
        superlu_default,
        "scipy.sparse.linalg.splu(A - σE) with SciPy's defaults: COLAMD column "
        "ordering, diag_pivot_thresh = 1.0 (partial pivoting)",
        True,
    ),
    "superlu_structural_matching_amd": (
        superlu_structural_amd,
        "row permutation from scipy.sparse.csgraph.maximum_bipartite_matching (zero-free "
        "diagonal), AMD (SuiteSparse amd_l_order) on P + Pᵀ applied symmetrically, "
        "splu(permc_spec='NATURAL', diag_pivot_thresh=0.1, SymmetricMode=True)",
        False,
    ),
    "superlu_max_product_matching_amd": (
        superlu_max_product_amd,
        "row permutation maximising the product of the diagonal "
        "(scipy.sparse.csgraph.min_weight_full_bipartite_matching on log-weights of "
        "|A - σE|), AMD on P + Pᵀ applied symmetrically, splu(permc_spec='NATURAL', "
        "diag_pivot_thresh=0.1, SymmetricMode=True)",
        False,
    ),
    "superlu_max_product_matching_mmd": (
        superlu_max_product_mmd,
        "max-product row permutation (as above), then "
        "splu(permc_spec='MMD_AT_PLUS_A', diag_pivot_thresh=0.1, SymmetricMode=True) "
        "(SuperLU's own minimum degree on P + Pᵀ)",
        False,
    ),
    "umfpack": (
        umfpack_irstep0,
        "UMFPACK 5.7 (SuiteSparse 5.12, Debian libumfpack5, called through ctypes as "
        "scikit-umfpack would) with its default strategy and ordering, IRSTEP = 0",
        False,
    ),
    "umfpack_refined": (
        umfpack_refined,
        "UMFPACK as above with all its defaults, IRSTEP = 2 (up to two steps of "
        "iterative refinement per solve)",
        False,
    ),
}


def run_named(cache, name, sigma, nev, ncv, tol):
    """`run` with the configuration `name`, loading the pencil from the `.npz` files
    `cache + "_A.npz"` / `"_E.npz"` (scipy.sparse.save_npz), for a child process
    with a time limit. Loading is not timed. A run shorter than WARM_SECONDS is
    repeated and the second (warm) run returned, as ours is timed."""
    import scipy.sparse as sp

    a = sp.load_npz(cache + "_A.npz").tocsc()
    e = sp.load_npz(cache + "_E.npz").tocsc()
    out = run(a, e, sigma, nev, ncv, tol, CONFIGS[name][0])
    if out["total"] < WARM_SECONDS:
        out = run(a, e, sigma, nev, ncv, tol, CONFIGS[name][0])
        out["warm"] = True
    return out


# runs shorter than this [s] are repeated in their child process, the second timed
WARM_SECONDS = 2.0
