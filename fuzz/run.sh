#!/usr/bin/env bash
# Runs every fuzz target (cargo-fuzz: libFuzzer with AddressSanitizer, nightly toolchain), each
# starting from the inputs that once found a bug (fuzz/regressions/TARGET/).
#
#   bash fuzz/run.sh             CI: each target for 10 s, two at a time (skipped, and said so,
#                                without a nightly), built unoptimized (--dev: half the build's
#                                CPU; 10 s replay the regressions and smoke-test each target)
#   bash fuzz/run.sh SECONDS     each target for SECONDS, with libFuzzer's final statistics
#   bash fuzz/run.sh --build     only builds every target as CI runs them (tests/run starts it
#                                first thing, niced)
#   bash fuzz/run.sh --cpu SECONDS [TARGET ...]
#                                each target until it has used SECONDS of CPU (its hour on a busy
#                                machine, at nice 19), keeping its corpus in fuzz/corpus/TARGET
#
# A crash leaves its input in fuzz/artifacts/TARGET/; add it to fuzz/regressions/TARGET/ under
# a name that says what it found, with the fix (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
cpu_budget=""
if [ "${1:-}" = "--cpu" ]; then
  cpu_budget="${2:?--cpu needs SECONDS}"
  shift 2
fi
seconds="${1:-10}"
# CI's build (no SECONDS given) unoptimized; long runs as cargo-fuzz builds by default
# (optimized, with debug assertions: passing its -O would turn those off)
build_mode=()
if [ -z "$cpu_budget" ] && { [ $# = 0 ] || [ "$1" = --build ]; }; then build_mode=(--dev); fi
targets=(fmi_calls parachute_calls instantiation state_blobs material_files campaign_folders)
if [ -n "$cpu_budget" ]; then
  [ $# -gt 0 ] && targets=("$@")
  seconds=$((cpu_budget * 100)) # the wall-time limit only stops a run that gets no CPU at all
fi

# The CPU seconds (user + system) that process $1 has used, from /proc.
cpu_seconds() {
  local f
  { read -ra f < "/proc/$1/stat"; } 2>/dev/null || { echo gone; return; }
  echo $(((f[13] + f[14]) / $(getconf CLK_TCK)))
}

if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: no nightly toolchain here, the fuzz targets were not run (their proptest twins were)"
  exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install --locked cargo-fuzz >/dev/null 2>&1
fi

if [ "${1:-}" = "--build" ]; then
  cargo +nightly fuzz build "${build_mode[@]}"
  exit
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One target: its corpus seeded from its regressions, its run, its one-line report.
fuzz_one() {
  local t=$1 corpus start runner stopped fuzzer used status runs cov
  corpus="$work/$t"
  [ -n "$cpu_budget" ] && corpus="fuzz/corpus/$t"
  mkdir -p "$corpus"
  if [ -d "fuzz/regressions/$t" ]; then cp "fuzz/regressions/$t"/* "$corpus/" 2>/dev/null || true; fi
  cargo +nightly fuzz build "${build_mode[@]}" "$t" >"$work/$t.log" 2>&1 || { cat "$work/$t.log" >&2; return 1; }
  # -rss_limit_mb: each FMI instance is small, but ASan's shadow memory is not
  start=$SECONDS
  cargo +nightly fuzz run "${build_mode[@]}" "$t" "$corpus" -- -max_total_time="$seconds" -rss_limit_mb=4096 \
    -print_final_stats=1 >"$work/$t.log" 2>&1 &
  runner=$!
  stopped=""
  if [ -n "$cpu_budget" ]; then
    # libFuzzer counts wall time; stop it (SIGINT: it prints its statistics) at its CPU budget.
    fuzzer=""
    while kill -0 "$runner" 2>/dev/null; do
      sleep 5
      [ -z "$fuzzer" ] && fuzzer=$(pgrep -n -f "fuzz/target/.*/$t " || true)
      [ -z "$fuzzer" ] && continue
      used=$(cpu_seconds "$fuzzer")
      # gone: it ended by itself (a finding); cargo-fuzz reports it
      [ "$used" = gone ] && break
      if [ "$used" -ge "$cpu_budget" ]; then
        kill -INT "$fuzzer" 2>/dev/null && stopped=1
        break
      fi
    done
  fi
  status=0
  wait "$runner" || status=$?
  # stopped by us at the budget: libFuzzer says so, and cargo-fuzz reports its exit code 72
  if [ -n "$stopped" ] && grep -q 'libFuzzer: run interrupted' "$work/$t.log"; then status=0; fi
  if [ "$status" != 0 ]; then
    tail -40 "$work/$t.log" >&2
    echo "fuzz: $t found a failure (its input is in fuzz/artifacts/$t/)" >&2
    return 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$work/$t.log" | tail -1 | grep -o '[0-9]*' || echo "?")
  if [ -n "$cpu_budget" ]; then
    echo "fuzz: $t: $runs runs in $cpu_budget s of CPU ($((SECONDS - start)) s of wall time), coverage $cov edges, corpus $(ls "$corpus" | wc -l) inputs, no failure"
    grep -E '^stat::' "$work/$t.log"
  else
    echo "fuzz: $t: $runs runs in $seconds s, coverage $cov edges, no failure"
  fi
}

if [ -n "$cpu_budget" ]; then
  for t in "${targets[@]}"; do fuzz_one "$t" || exit 1; done
else
  # two targets at a time: each run is one process for its seconds, and the machines have two
  # cores; each pair's reports in order after it
  for ((i = 0; i < ${#targets[@]}; i += 2)); do
    pids=()
    for t in "${targets[@]:i:2}"; do
      fuzz_one "$t" >"$work/$t.out" 2>&1 &
      pids+=($!)
    done
    failed=0
    for p in "${pids[@]}"; do wait "$p" || failed=1; done
    for t in "${targets[@]:i:2}"; do cat "$work/$t.out"; done
    [ "$failed" = 0 ] || exit 1
  done
fi
echo "fuzz: passed"
