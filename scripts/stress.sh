#!/usr/bin/env bash
# Measures the failure rate and keeps every failure for diagnosis: runs the main
# job (the paper scenario, distributed, --no-plots) K times, then the integration
# suite M times (or one test R times), one after the other. Every failure is kept
# under OUT/failures/: a failed paper run's run directory and log, and for a
# failed test what it printed (OUT/failures/<where>/<test>.output.log) and its
# scratch directory with the run directories it made (<test>.<pid>/). It ends
# with a census: test, failure signature (the first line that says why), count.
#
#   scripts/stress.sh [--runs K] [--suites M] [--all] [--test NAME --repeat R] [--hog]
#                     [--out DIR]
#   (defaults: --runs 20 --suites 3; --test runs `ctest -R '^NAME$'` R times, default 10;
#   --all: each suite is the whole ctest suite, not only the integration tests)
# --hog: a CPU hog (a busy loop) on the second core the whole time, as on a busy machine:
# the suite must hold there too (no test may decide on a time or a rate).
# Exit 0 only if everything passed.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=20 suites=3 out="" test="" repeat=10 hog=0 labels=(-L integration)
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="${2:-}"; shift 2 ;;
    --suites) suites="${2:-}"; shift 2 ;;
    --test) test="${2:-}"; shift 2 ;;
    --repeat) repeat="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --hog) hog=1; shift ;;
    --all) labels=(); shift ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "stress: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in runs suites repeat; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || { echo "stress: --$v must be a count, not '${!v}'" >&2; exit 2; }
done
if [ -n "$test" ]; then
  [[ "$test" =~ ^[A-Za-z0-9_.]+$ ]] || { echo "stress: --test must be a test name, not '$test'" >&2; exit 2; }
  runs=0 suites=0
fi
bash "$root/scripts/build_if_missing.sh" fire_server || exit 1
if [ -n "$test" ] && ! (cd "$root/build" && ctest -N -R "^$test\$" | grep -c "Test *#" > /dev/null); then
  echo "stress: no test named '$test' (ctest -N lists them)" >&2; exit 2
fi
[ -n "$out" ] || out="$(mktemp -d /tmp/wildfire_stress.XXXXXX)"
mkdir -p "$out/failures"
census="$out/failures/census.tsv"
: > "$census"
hog_pid=""
if [ $hog -eq 1 ]; then
  taskset -c "$(( $(nproc) - 1 ))" sh -c 'while :; do :; done' &
  hog_pid=$!
  trap '[ -n "$hog_pid" ] && kill "$hog_pid" 2>/dev/null' EXIT
fi
echo "stress: $runs paper runs, $suites ${labels[*]:+integration }suites${test:+, $test $repeat times}${hog_pid:+, a CPU hog on core $(( $(nproc) - 1 ))}; logs in $out"

# What a failure says first: the first FAIL: line, else a FAILED/error line, else the last line.
signature() {  # log
  local s
  s="$(grep -m1 -E '^FAIL:' "$1")" ||
    s="$(grep -m1 -E 'FAILED|[Ee]rror|Timeout|terminate|Assertion|Segmentation' "$1")" ||
    s="$(grep -v '^\s*$' "$1" | tail -n 1)"
  # Numbers that change from run to run (pids, steps, times) do not make a new signature.
  printf '%s' "$s" | sed -E 's/^ +//; s/[0-9]+(\.[0-9]+)?/N/g' | cut -c1-160
}

ok=0 times=()
for i in $(seq 1 "$runs"); do
  dir="$out/run_$i"
  t0=$(date +%s.%N)
  bash "$root/scripts/run_swarm.sh" --no-plots --quiet --out "$dir" > "$out/run_$i.log" 2>&1
  rc=$?
  t=$(echo "$(date +%s.%N) - $t0" | bc)
  if [ $rc -eq 0 ]; then
    ok=$((ok + 1)); times+=("$t")
    rm -rf "$dir" "$out/run_$i.log"  # 35 MB a run; only failures are kept
  else
    mv "$dir" "$out/failures/run_$i" 2>/dev/null
    mv "$out/run_$i.log" "$out/failures/run_$i.log"
    sig="$(signature "$out/failures/run_$i.log")"
    printf 'paper_run\t%s\n' "$sig" >> "$census"
    echo "stress: run $i FAILED (exit $rc, $t s): $sig (kept in $out/failures/run_$i)"
  fi
done
spread() { [ $# -gt 0 ] && printf '%s\n' "$@" | sort -n |
  awk '{a[NR]=$1} END{if (NR) printf "min %.1f s, median %.1f s, max %.1f s", a[1], a[int((NR+1)/2)], a[NR]}'; }
[ "$runs" -eq 0 ] || echo "stress: paper runs: $ok of $runs completed ($(spread "${times[@]}"))"

# One ctest invocation; failed tests' output and scratch directories are kept.
ctest_once() {  # name args...
  local name="$1"; shift
  local keep="$out/failures/$name" log="$out/$name.log" rc t0 t
  t0=$(date +%s.%N)
  (cd "$root/build" && WILDFIRE_KEEP_FAILED="$keep" ctest --output-on-failure --timeout 300 -j 2 "$@") > "$log" 2>&1
  rc=$?
  t=$(echo "$(date +%s.%N) - $t0" | bc)
  if [ $rc -eq 0 ]; then
    rm -f "$log"; rm -rf "$keep"; LAST_T="$t"; return 0
  fi
  mkdir -p "$keep"
  mv "$log" "$keep/ctest.log"
  local failed
  failed="$(sed -n '/The following tests FAILED/,$p' "$keep/ctest.log" | grep -oE '^\s+[0-9]+ - [^ ]+' | awk '{print $3}')"
  [ -n "$failed" ] || failed="(ctest)"
  for f in $failed; do
    # The test's section of the log: from its result line to the next test's.
    awk -v t="$f" '$0 ~ ("Test +#[0-9]+: " t " ") {on=1; print; next}
                   on && /^ *([0-9]+\/[0-9]+ Test|Start) +#?[0-9]+/ {on=0} on' "$keep/ctest.log" > "$keep/$f.output.log"
    [ -s "$keep/$f.output.log" ] || cp "$keep/ctest.log" "$keep/$f.output.log"
    local sig; sig="$(signature "$keep/$f.output.log")"
    printf '%s\t%s\n' "$f" "$sig" >> "$census"
    echo "stress: $name: $f FAILED ($t s): $sig"
  done
  echo "stress:   kept in $keep"
  LAST_T="$t"
  return 1
}

sok=0 stimes=()
for i in $(seq 1 "$suites"); do
  if ctest_once "suite_$i" "${labels[@]}"; then sok=$((sok + 1)); stimes+=("$LAST_T"); fi
done
[ "$suites" -eq 0 ] || echo "stress: integration suites: $sok of $suites passed ($(spread "${stimes[@]}"))"

tok=0 ttimes=()
if [ -n "$test" ]; then
  for i in $(seq 1 "$repeat"); do
    if ctest_once "${test}_$i" -R "^$test\$"; then tok=$((tok + 1)); ttimes+=("$LAST_T"); fi
  done
  echo "stress: $test: $tok of $repeat passed ($(spread "${ttimes[@]}"))"
fi

echo "stress: failure census (test, count, signature):"
if [ -s "$census" ]; then
  sort "$census" | uniq -c | sort -rn | sed -E 's/^ *([0-9]+) /\1\t/' |
    awk -F'\t' '{printf "  %-26s %5d  %s\n", $2, $1, $3}'
else
  echo "  (none)"
fi
[ $ok -eq "$runs" ] && [ $sok -eq "$suites" ] && [ $tok -eq "$( [ -n "$test" ] && echo "$repeat" || echo 0)" ]
