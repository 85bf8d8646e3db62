#!/usr/bin/env bash
# Runs the libFuzzer harnesses (tests/fuzz: the scenario loader and flags, every
# DDS sample from raw bytes, the view assembler, .npy and raster input, the live
# view's HTTP requests, the delay stage's packets), each for S seconds, on the
# AddressSanitizer + UBSan build (built first if needed: scripts/build.sh --sanitize
# address,undefined). Each starts from its seed corpus (tests/fuzz/corpus/NAME,
# never written) plus what earlier runs found (OUT/NAME/corpus), with its
# dictionary where it has one. Prints, per harness, the executions, their rate and
# the coverage reached (libFuzzer's cov: edges, ft: features); a crash, a leak, a
# timeout or an out-of-memory input is kept as OUT/NAME/crash-* (or leak-,
# timeout-, oom-) and the script exits 1. Keep a crash input that a fix makes pass
# in tests/fuzz/corpus/NAME/: every build's ctest runs it again.
#
#   scripts/fuzz.sh [--seconds S] [--out DIR] [HARNESS ...]
#   (default: 10 s each, every harness, OUT = build-address-undefined/fuzz)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all=(scenario_fuzz dds_samples_fuzz view_assembler_fuzz npy_fuzz live_query_fuzz delay_packet_fuzz channel_packet_fuzz)
seconds=10 out="" harnesses=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) [ $# -ge 2 ] || { echo "fuzz: --seconds needs a value" >&2; exit 2; }; seconds="$2"; shift 2 ;;
    --out) [ $# -ge 2 ] || { echo "fuzz: --out needs a folder" >&2; exit 2; }; out="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz: unknown flag '$1' (see --help)" >&2; exit 2 ;;
    *) printf '%s\n' "${all[@]}" | grep -qx -- "$1" ||
         { echo "fuzz: no harness '$1' (one of: ${all[*]})" >&2; exit 2; }
       harnesses+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -ge 1 ] || { echo "fuzz: --seconds = $seconds: must be a whole number >= 1" >&2; exit 2; }
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")
build="$root/build-address-undefined"
targets=(); for h in "${harnesses[@]}"; do targets+=(--target "$h"); done
mkdir -p "$build"
bash "$root/scripts/build.sh" --sanitize address,undefined "${targets[@]}" > "$build/fuzz-build.log" 2>&1 ||
  { tail -n 30 "$build/fuzz-build.log" >&2; echo "fuzz: the sanitized build failed ($build/fuzz-build.log)" >&2; exit 1; }
[ -n "$out" ] || out="$build/fuzz"
source "$root/tests/sanitizers/options.sh"  # the suite's own options (halt on the first report)
failed=0
printf '%-20s %10s %8s %7s %7s %7s  %s\n' harness execs exec/s cov ft corpus verdict
for h in "${harnesses[@]}"; do
  dir="$out/$h"
  mkdir -p "$dir/corpus"
  dict=(); [ -f "$root/tests/fuzz/$h.dict" ] && dict=(-dict="$root/tests/fuzz/$h.dict")
  # -timeout: one input over 10 s is a hang; -rss_limit_mb: over 2 GB is a leak or an
  # unbounded allocation; the harness's own Bug() aborts, which libFuzzer reports as a crash.
  (cd "$dir" && timeout -k 10 $((seconds + 120)) "$build/bin/$h" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$dir/" "${dict[@]}" \
      "$dir/corpus" "$root/tests/fuzz/corpus/$h" > "$dir/log" 2>&1)
  rc=$?
  stats="$(grep -E '^#[0-9]+.*(DONE|INITED|pulse|NEW|REDUCE)' "$dir/log" | tail -n 1)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log")"
  cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$stats")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$stats")"
  corpus="$(ls "$dir/corpus" | wc -l)"
  found="$(ls "$dir" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | head -n 3 | tr '\n' ' ')"
  verdict=ok
  if [ $rc -ne 0 ] || [ -n "$found" ]; then
    verdict="FAILED (exit $rc) ${found:-see $dir/log}"
    failed=1
  fi
  printf '%-20s %10s %8s %7s %7s %7s  %s\n' "$h" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$corpus" "$verdict"
  if [ "$verdict" != ok ]; then
    grep -E 'ERROR|SUMMARY|fuzz: |==[0-9]+==|#[0-9]+ 0x' "$dir/log" | head -n 12 | sed 's/^/    /'
  fi
done
exit $failed
