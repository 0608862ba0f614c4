"""Peer solvers for bench/peers.py: ARPACK (SciPy) with SuperLU or UMFPACK, SLEPc
(slepc4py) with MUMPS or UMFPACK, each in the configurations listed in
`configs.py`. Every run returns a `Run` record (times, fill, ordering, counts)."""
