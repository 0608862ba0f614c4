#!/usr/bin/env bash
# The browser check must fail on the study page as the study binary wrote it before
# the page moved onto the document model (commit 0936116, kept in
# .ci/fixtures/study_before/: index.html and report.md of
# studies/examples/campbell_4_blades.toml). The page is put beside the figures of a
# current run of the same study (same file names), so that every linked figure
# exists, and checked. Fails unless the check fails for each of these reasons: at
# 390 px the linked figures overflow the page sideways and the inlined one's text
# renders below 10 px; the figures are linked files (the page copied alone shows
# only the inlined one); the Markdown and the HTML headings differ.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
(cd "$root" && cargo build -q --release --bin study)
"$root/target/release/study" "$root/studies/examples/campbell_4_blades.toml" --out "$tmp/study_before" --quiet
cp "$root/.ci/fixtures/study_before/index.html" "$root/.ci/fixtures/study_before/report.md" "$tmp/study_before/"
if bash "$root/.ci/browser_check.sh" "$tmp/study_before/index.html" > "$tmp/out.txt" 2>&1; then
  echo "browser check passed on the old study page: it checks nothing" >&2
  exit 1
fi
for want in 'page scrolls sideways' 'free_rotation.svg: smallest text renders at' 'figures shown' 'differs: index.html'; do
  if ! grep -q "$want" "$tmp/out.txt"; then
    echo "browser check on the old study page did not report: $want" >&2
    cat "$tmp/out.txt" >&2
    exit 1
  fi
done
echo "browser check fails on the old study page as it should: overflow, figure text below 10 px, figures not self-contained, headings differ"
