#!/usr/bin/env bash
# Real-browser check of the report pages: the paper report (report/index.html) and
# the page of an example study with a Campbell diagram and mode shapes
# (studies/examples/campbell_4_blades.toml, written to target/browser-check/). Installs Debian's chromium
# and playwright-core (no browser download) if missing, then runs
# browser_check.mjs (see its header for the assertions). Screenshots at 1400 px and
# 390 px go to report/screenshots/.
#   bash .ci/browser_check.sh [PAGE.html ...]   check these pages instead
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
if ! command -v chromium >/dev/null 2>&1; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
dir="$root/target/browser-check"
if [ ! -d "$dir/node_modules/playwright-core" ]; then
  mkdir -p "$dir"
  (cd "$dir" && npm init -y >/dev/null && npm install --silent --no-audit --no-fund playwright-core@1 >/dev/null)
fi
cp "$root/.ci/browser_check.mjs" "$dir/browser_check.mjs"
if [ "$#" -gt 0 ]; then
  node "$dir/browser_check.mjs" "$root/target/browser-check/shots" "$@"
  exit
fi
# the page of an example study with a Campbell diagram and mode shapes, written by
# the current study binary
study="$dir/campbell_4_blades"
(cd "$root" && cargo build -q --release --bin study)
"$root/target/release/study" "$root/studies/examples/campbell_4_blades.toml" --out "$study" --quiet
node "$dir/browser_check.mjs" "$root/report/screenshots" "$root/report/index.html" "$study/index.html"
