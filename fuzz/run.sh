#!/usr/bin/env bash
# Runs every fuzz target (cargo-fuzz: libFuzzer with AddressSanitizer, nightly toolchain), each
# starting from the inputs that once found a bug (fuzz/regressions/TARGET/).
#
#   bash fuzz/run.sh             CI: each target for 10 s (skipped, and said so, without a nightly)
#   bash fuzz/run.sh SECONDS     each target for SECONDS, with libFuzzer's final statistics
#
# A crash leaves its input in fuzz/artifacts/TARGET/; add it to fuzz/regressions/TARGET/ under
# a name that says what it found, with the fix (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
targets=(fmi_calls parachute_calls instantiation state_blobs material_files campaign_folders)

if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: no nightly toolchain here, the fuzz targets were not run (their proptest twins were)"
  exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install --locked cargo-fuzz >/dev/null 2>&1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  if [ -d "fuzz/regressions/$t" ]; then cp "fuzz/regressions/$t"/* "$work/$t/" 2>/dev/null || true; fi
  # -rss_limit_mb: each FMI instance is small, but ASan's shadow memory is not
  cargo +nightly fuzz run "$t" "$work/$t" -- -max_total_time="$seconds" -rss_limit_mb=4096 \
    -print_final_stats=1 >"$work/$t.log" 2>&1 || {
    tail -40 "$work/$t.log" >&2
    echo "fuzz: $t found a failure (its input is in fuzz/artifacts/$t/)" >&2
    exit 1
  }
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$work/$t.log" | tail -1 | grep -o '[0-9]*' || echo "?")
  echo "fuzz: $t: $runs runs in $seconds s, coverage $cov edges, no failure"
done
echo "fuzz: passed"
