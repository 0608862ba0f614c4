#!/usr/bin/env bash
# Runs pyBModes on the vendored reference decks and writes validation/pybmodes/pybmodes.json
# (the frequencies), then times pyBModes and rotorfrm on the same decks in the same run and
# writes validation/pybmodes/timing.json.
# Creates a private venv under target/ (not committed); needs python3, PyPI access and cargo.
# Usage: bash validation/pybmodes/run.sh [--timing]   (from anywhere inside the repository;
#        --timing: only the timing, timing.json)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$root/target/pybmodes-venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check \
    "pybmodes==1.19.1" "pyyaml==6.0.3"
cd "$root"
if [ "${1:-}" != "--timing" ]; then
    "$venv/bin/python" "$here/run.py" --out "$here/pybmodes.json"
fi
cargo build --release --quiet --example pybmodes_timing
"$venv/bin/python" "$here/timing.py" --out "$here/timing.json" \
    --ours "$root/target/release/examples/pybmodes_timing"
