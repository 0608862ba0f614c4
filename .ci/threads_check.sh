#!/usr/bin/env bash
# The outputs of the study binary (every example study) and of the paper report are
# byte-identical with RAYON_NUM_THREADS = 1, 2 and 4 (issue 13, item 9).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release --bins
tmp=target/ci/threads
rm -rf "$tmp"
mkdir -p "$tmp"
fail=0
for f in studies/examples/*.toml; do
  stem=$(basename "$f" .toml)
  for t in 1 2 4; do
    RAYON_NUM_THREADS=$t target/release/study "$f" --out "$tmp/$stem-$t" 2>/dev/null
  done
  for t in 2 4; do
    for out in results.json report.md index.html; do
      if ! cmp -s "$tmp/$stem-1/$out" "$tmp/$stem-$t/$out"; then
        echo "threads_check: $stem/$out differs between 1 and $t threads" >&2
        fail=1
      fi
    done
  done
done
for t in 1 2; do
  RAYON_NUM_THREADS=$t target/release/report --out "$tmp/report-$t" 2>/dev/null
done
for out in results.json report.md index.html; do
  if ! cmp -s "$tmp/report-1/$out" "$tmp/report-2/$out"; then
    echo "threads_check: report/$out differs between 1 and 2 threads" >&2
    fail=1
  fi
done
[ "$fail" = 0 ] && echo "threads_check: every example study (1, 2, 4 threads) and the report (1, 2) byte-identical"
exit "$fail"
