#!/usr/bin/env bash
# Real-browser check of report/index.html: installs Debian's chromium and
# playwright-core (no browser download) if missing, then runs browser_check.mjs.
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
node "$dir/browser_check.mjs" "$root"
