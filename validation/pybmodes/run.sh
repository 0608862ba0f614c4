#!/usr/bin/env bash
# Runs pyBModes on the vendored reference decks and writes validation/pybmodes/pybmodes.json.
# Creates a private venv under target/ (not committed); needs python3 and PyPI access.
# Usage: bash validation/pybmodes/run.sh        (from anywhere inside the repository)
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
"$venv/bin/python" "$here/run.py" --out "$here/pybmodes.json" "$@"
