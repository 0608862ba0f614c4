#!/usr/bin/env bash
# The browser check must fail on the report as it was before the redesign (commit
# 210e5a3: Times body font, tables overflowing the page, figures as separate files,
# a Markdown and an HTML page with different headings). Extracts that report into
# a temporary directory, runs the check on it and fails unless the check fails for
# each of those reasons.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
old=210e5a3
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/report/figures"
for f in index.html report.md; do git -C "$root" show "$old:report/$f" > "$tmp/report/$f"; done
for f in $(git -C "$root" ls-tree --name-only "$old" report/figures/); do
  git -C "$root" show "$old:$f" > "$tmp/report/figures/$(basename "$f")"
done
if bash "$root/.ci/browser_check.sh" "$tmp/report/index.html" > "$tmp/out.txt" 2>&1; then
  echo "browser check passed on the old report ($old): it checks nothing" >&2
  exit 1
fi
for want in 'not the sans-serif stack' 'page scrolls sideways' 'figures shown' 'heading 2 differs'; do
  if ! grep -q "$want" "$tmp/out.txt"; then
    echo "browser check on the old report ($old) did not report: $want" >&2
    cat "$tmp/out.txt" >&2
    exit 1
  fi
done
echo "browser check fails on the old report ($old) as it should: font, overflow, figures not self-contained, headings differ"
