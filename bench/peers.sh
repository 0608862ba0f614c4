#!/usr/bin/env bash
# Side-by-side benchmark (bench/README.md): installs the peers from Debian, exports
# the pencils with the bench binary (which also writes bench/scaling.json), then
# times SciPy/ARPACK and SLEPc on them (bench/peers.json).
set -euo pipefail
cd "$(dirname "$0")/.."
# Debian's interpreter (the Debian SciPy/SLEPc packages live there, not in pyenv)
PY=/usr/bin/python3
if ! "$PY" -c "import scipy, slepc4py" 2>/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
        python3-scipy python3-petsc4py-real python3-slepc4py-real >/dev/null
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
if [ ! -d target/pencils ] || [ "${REEXPORT:-0}" = 1 ]; then
    cargo run --release --bin bench -- --export target/pencils
fi
"$PY" bench/peers.py --pencils target/pencils --out bench/peers.json "$@"
