#!/usr/bin/env bash
# Side-by-side benchmark (bench/README.md): installs the peers from Debian, exports
# the pencils with the bench binary, then times ours, ARPACK (SciPy) and SLEPc on
# them in every configuration of bench/peerlib (bench/peers.json).
#   REEXPORT=1 bash bench/peers.sh     re-export the pencils first
#   bash bench/peers.sh --elements 100,300 --out target/peers_small.json
set -euo pipefail
cd "$(dirname "$0")/.."
# Debian's interpreter (the Debian SciPy/SLEPc packages live there, not in pyenv)
PY=/usr/bin/python3
# SciPy (ARPACK, SuperLU), petsc4py/slepc4py (PETSc 3.18 with MUMPS 5.5 and UMFPACK);
# UMFPACK and AMD (SuiteSparse 5.12: libumfpack5, libamd2) come in as their dependencies
if ! "$PY" -c "import scipy, slepc4py" 2>/dev/null \
    || ! ldconfig -p | grep -q 'libumfpack.so.5' || ! ldconfig -p | grep -q 'libamd.so.2'; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
        python3-scipy python3-petsc4py-real python3-slepc4py-real libumfpack5 libamd2 >/dev/null
fi
# Debian's petsc4py/slepc4py find their libraries through PETSC_DIR/SLEPC_DIR
if [ -z "${PETSC_DIR:-}" ]; then
    PETSC_DIR=$(ls -d /usr/lib/petscdir/petsc*/*-real 2>/dev/null | head -1 || true)
    [ -n "$PETSC_DIR" ] && export PETSC_DIR
fi
if [ -z "${SLEPC_DIR:-}" ]; then
    SLEPC_DIR=$(ls -d /usr/lib/slepcdir/slepc*/*-real 2>/dev/null | head -1 || true)
    [ -n "$SLEPC_DIR" ] && export SLEPC_DIR
fi
cargo build --release --bin bench
if [ ! -d target/pencils/rotor_3000 ] || [ "${REEXPORT:-0}" = 1 ]; then
    # one operating point per mesh (10 to 3000 elements per blade, orders 485 to
    # 108 125); the scaling numbers of this run go to target/, not bench/scaling.json
    target/release/bench --elements 10,30,100,300,1000,3000 --repeats 1 --dense-max 0 \
        --out target/export_scaling.json --export target/pencils
fi
"$PY" bench/peers.py --pencils target/pencils --out bench/peers.json "$@"
