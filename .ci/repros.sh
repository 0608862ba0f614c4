#!/usr/bin/env bash
# Every reliability reproducer of issue 13 (tests/repros/reliability/, the copies of
# shared/repros/reliability/) run through the study binary as a user would: under
# `ulimit -v 4000000` (4 GB of address space) and `timeout 120`. Prints a table of
# exit status, wall time, CPU time (user+sys), peak RSS and the first line of stderr,
# and fails on an abnormal exit (101 panic, 134 abort, 137 kill, 124 timeout), on an
# exit status other than 0/1/2, or on a failure whose message names no field
# (`file.toml: some.field: cause` or a `case[i]` / row line) and no cause.
#
# Special runs: nonatomic_write_second after nonatomic_write_base into one --out
# under `ulimit -f 100`; concurrent_A and concurrent_B at once into one --out;
# export_filename_too_long with --export-matrices.
# The heavy 1000-value sweep (stackoverflow_memgrowth_heavy_sweep1000, 1014 DOFs,
# sparse lowest-modes path) is judged like the others: measured 90-120 s wall, 174-227 s
# CPU (three runs on 2 idle cores; one exceeded the 120 s timeout), 913 MB peak RSS.
#
# Not in .ci/run: it takes ~5.5 min of wall time (3.5 min of CPU) on 2 shared cores,
# 1.5 of them the heavy sweep; the 1000-blade Krylov–Schur repro
# (40 s CPU) and the 300-row studies dominate the rest. Usage: bash .ci/repros.sh [table.md]
set -uo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release --bin study || exit 1
bin=$PWD/target/release/study
dir=$PWD/tests/repros/reliability
tmp=$PWD/target/ci/repros
rm -rf "$tmp"
mkdir -p "$tmp"
table=${1:-$tmp/table.md}
fail=0

echo "| file | exit | wall [s] | CPU [s] | peak RSS [MB] | first line of stderr |" >"$table"
echo "|---|---|---|---|---|---|" >>"$table"

# run NAME OUTDIR LIMIT_F ARGS...: one limited run; sets $code and writes the row
run() {
  local name=$1 out=$2 fsize=$3
  shift 3
  local log=$tmp/$name.stderr tv=$tmp/$name.time
  local limit="ulimit -v 4000000"
  [ "$fsize" != - ] && limit="$limit; ulimit -f $fsize"
  sh -c "$limit; exec /usr/bin/time -v -o '$tv' timeout ${TIMEOUT:-120} '$bin' \"\$@\" --out '$out'" \
    sh "$@" 2>"$log" >/dev/null
  code=$?
  row "$name" "$code" "$log" "$tv"
}

# row NAME CODE STDERR TIMEFILE: judges one run and appends its table row
row() {
  local name=$1 code=$2 log=$3 tv=$4
  local wall cpu rss first
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,t,":"); s=0; for(i=1;i<=n;i++) s=s*60+t[i]; printf "%.2f", s}' "$tv" 2>/dev/null)
  cpu=$(awk -F': ' '/User time/ {u=$2} /System time/ {s=$2} END {printf "%.2f", u+s}' "$tv" 2>/dev/null)
  rss=$(awk -F': ' '/Maximum resident/ {printf "%d", $2/1024}' "$tv" 2>/dev/null)
  # the first line that is not the progress meter
  first=$(tr '\r' '\n' <"$log" | grep -v '^\s*$' | grep -Ev '[0-9]+/[0-9]+ points, .*elapsed' |
    head -1 | cut -c1-200 | sed 's/|/\\|/g')
  local verdict=ok
  case $code in
    0 | 1 | 2) ;;
    *) verdict="abnormal exit $code" ;;
  esac
  if [ "$verdict" = ok ] && [ "$code" != 0 ]; then
    # a failure names a field (`x.toml: a.b: `, `case[i]`, `--flag`) and says why
    if ! grep -Eq '\.toml: [A-Za-z_(][][A-Za-z0-9_.() -]*: .{12,}|case\[[0-9]+\]|--[a-z-]+|ulimit' "$log"; then
      verdict="message names no field"
    fi
  fi
  if [ "$verdict" != ok ]; then
    echo "repros: $name: $verdict" >&2
    fail=1
  fi
  echo "| $name | $code | $wall | $cpu | $rss | ${first:-} |" >>"$table"
  [ "$verdict" != ok ] && echo "|  | ($verdict) | | | | |" >>"$table"
  return 0
}

for f in "$dir"/*.toml; do
  name=$(basename "$f" .toml)
  case $name in
    nonatomic_write_second | concurrent_B) continue ;; # run with their partners
    nonatomic_write_base)
      run "$name" "$tmp/nonatomic" - "$f"
      run nonatomic_write_second "$tmp/nonatomic" 100 "$dir/nonatomic_write_second.toml"
      ;;
    concurrent_A)
      out=$tmp/concurrent
      for x in A B; do
        sh -c "ulimit -v 4000000; exec /usr/bin/time -v -o '$tmp/concurrent_$x.time' timeout 120 '$bin' '$dir/concurrent_$x.toml' --out '$out'" \
          2>"$tmp/concurrent_$x.stderr" >/dev/null &
        eval "pid_$x=$!"
      done
      wait "$pid_A"
      code_A=$?
      wait "$pid_B"
      code_B=$?
      row concurrent_A "$code_A" "$tmp/concurrent_A.stderr" "$tmp/concurrent_A.time"
      row concurrent_B "$code_B" "$tmp/concurrent_B.stderr" "$tmp/concurrent_B.time"
      ;;
    export_filename_too_long) run "$name" "$tmp/$name" - "$f" --export-matrices "$tmp/$name-matrices" ;;
    *) run "$name" "$tmp/$name" - "$f" ;;
  esac
done

cat "$table"
exit $fail
