"""Debian's SuiteSparse (libumfpack5, libamd2) through ctypes: UMFPACK's sparse LU
(the library scikit-umfpack wraps for SciPy, here called directly because that
package is not in Debian) and AMD's approximate minimum degree ordering.

Integer-index ("dl") entry points; Control/Info indices and codes are those of
UMFPACK 5.x's umfpack.h (SuiteSparse 5.12 on Debian 12)."""

import ctypes
import ctypes.util

import numpy as np

UMFPACK_CONTROL = 20
UMFPACK_INFO = 90
# Control indices
PRL, STRATEGY, IRSTEP, ORDERING = 0, 5, 7, 10
# Info indices
STATUS, STRATEGY_USED, ORDERING_USED, LNZ, UNZ, NUMERIC_WALLTIME = 0, 18, 19, 43, 44, 75
STRATEGIES = {0: "auto", 1: "unsymmetric", 3: "symmetric"}
ORDERINGS = {0: "cholmod", 1: "amd", 2: "given", 3: "metis", 4: "best", 5: "none", 6: "user"}
SYS_A = 0  # solve A x = b

_I64 = ctypes.POINTER(ctypes.c_int64)
_F64 = ctypes.POINTER(ctypes.c_double)
_VP = ctypes.c_void_p


def _lib(name, soname):
    path = ctypes.util.find_library(name) or soname
    return ctypes.CDLL(path)


_umf = None
_amd = None


def available():
    """True when libumfpack and libamd load."""
    try:
        _load()
        return True
    except OSError:
        return False


def _load():
    global _umf, _amd
    if _umf is None:
        u = _lib("umfpack", "libumfpack.so.5")
        u.umfpack_dl_defaults.argtypes = [_F64]
        u.umfpack_dl_symbolic.argtypes = [ctypes.c_int64, ctypes.c_int64, _I64, _I64, _F64,
                                          ctypes.POINTER(_VP), _F64, _F64]
        u.umfpack_dl_symbolic.restype = ctypes.c_int64
        u.umfpack_dl_numeric.argtypes = [_I64, _I64, _F64, _VP, ctypes.POINTER(_VP), _F64, _F64]
        u.umfpack_dl_numeric.restype = ctypes.c_int64
        u.umfpack_dl_solve.argtypes = [ctypes.c_int64, _I64, _I64, _F64, _F64, _F64, _VP,
                                       _F64, _F64]
        u.umfpack_dl_solve.restype = ctypes.c_int64
        u.umfpack_dl_free_symbolic.argtypes = [ctypes.POINTER(_VP)]
        u.umfpack_dl_free_numeric.argtypes = [ctypes.POINTER(_VP)]
        _umf = u
    if _amd is None:
        a = _lib("amd", "libamd.so.2")
        a.amd_l_order.argtypes = [ctypes.c_int64, _I64, _I64, _I64, _F64, _F64]
        a.amd_l_order.restype = ctypes.c_int64
        _amd = a
    return _umf, _amd


def _p(a, t):
    return a.ctypes.data_as(t)


def amd_order(pattern):
    """AMD ordering of the pattern of `pattern + patternᵀ` (AMD symmetrises a
    square CSC pattern itself). Returns the permutation p: new index k is old p[k]."""
    _, amd = _load()
    m = pattern.tocsc()
    m.sort_indices()
    m.sum_duplicates()
    n = m.shape[0]
    ap = np.ascontiguousarray(m.indptr, dtype=np.int64)
    ai = np.ascontiguousarray(m.indices, dtype=np.int64)
    perm = np.empty(n, dtype=np.int64)
    info = np.zeros(20)
    status = amd.amd_l_order(n, _p(ap, _I64), _p(ai, _I64), _p(perm, _I64), None,
                             _p(info, _F64))
    if status < 0:
        raise RuntimeError(f"amd_l_order failed with status {status}")
    return perm


class Umfpack:
    """UMFPACK LU of a square CSC matrix: symbolic + numeric at construction,
    `solve(b)` afterwards. `strategy`/`ordering`/`irstep` override UMFPACK's
    defaults (None keeps them). Records the fill (nnz(L) + nnz(U) − n, both
    counted with their diagonal) and the strategy and ordering UMFPACK used."""

    def __init__(self, mat, strategy=None, ordering=None, irstep=None):
        umf, _ = _load()
        self._umf = umf
        m = mat.tocsc()
        m.sort_indices()
        self.n = m.shape[0]
        self.ap = np.ascontiguousarray(m.indptr, dtype=np.int64)
        self.ai = np.ascontiguousarray(m.indices, dtype=np.int64)
        self.ax = np.ascontiguousarray(m.data, dtype=np.float64)
        self.control = np.zeros(UMFPACK_CONTROL)
        umf.umfpack_dl_defaults(_p(self.control, _F64))
        self.control[PRL] = 0
        for idx, v in ((STRATEGY, strategy), (ORDERING, ordering), (IRSTEP, irstep)):
            if v is not None:
                self.control[idx] = v
        self.info = np.zeros(UMFPACK_INFO)
        sym = _VP()
        st = umf.umfpack_dl_symbolic(self.n, self.n, _p(self.ap, _I64), _p(self.ai, _I64),
                                     _p(self.ax, _F64), ctypes.byref(sym),
                                     _p(self.control, _F64), _p(self.info, _F64))
        if st != 0:
            raise RuntimeError(f"umfpack_dl_symbolic status {st}")
        self.strategy_used = STRATEGIES.get(int(self.info[STRATEGY_USED]), "?")
        self.ordering_used = ORDERINGS.get(int(self.info[ORDERING_USED]), "?")
        num = _VP()
        st = umf.umfpack_dl_numeric(_p(self.ap, _I64), _p(self.ai, _I64), _p(self.ax, _F64),
                                    sym, ctypes.byref(num), _p(self.control, _F64),
                                    _p(self.info, _F64))
        umf.umfpack_dl_free_symbolic(ctypes.byref(sym))
        if st != 0:
            umf.umfpack_dl_free_numeric(ctypes.byref(num))
            raise RuntimeError(f"umfpack_dl_numeric status {st} (1: singular)")
        self._num = num
        self.fill = int(self.info[LNZ] + self.info[UNZ]) - self.n

    def solve(self, b):
        b = np.ascontiguousarray(b, dtype=np.float64)
        x = np.empty_like(b)
        st = self._umf.umfpack_dl_solve(SYS_A, _p(self.ap, _I64), _p(self.ai, _I64),
                                        _p(self.ax, _F64), _p(x, _F64), _p(b, _F64),
                                        self._num, _p(self.control, _F64),
                                        _p(self.info, _F64))
        if st != 0:
            raise RuntimeError(f"umfpack_dl_solve status {st}")
        return x

    def __del__(self):
        if getattr(self, "_num", None):
            self._umf.umfpack_dl_free_numeric(ctypes.byref(self._num))
            self._num = None
