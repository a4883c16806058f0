#!/usr/bin/env bash
# Golden outputs: a guard on restructurings. `record` writes the SHA-256 of every output below
# into tests/golden/expected.sha256; `check` (run by tests/run) computes them again and compares,
# byte for byte. Recorded at the commit before the layout change (issue "one house with rooms");
# a change that alters an output on purpose re-records in the same commit and says why.
# Re-recorded since: cycles-*.csv, whose `index` now counts from 1 as the screen does (the
# other columns byte for byte the same); table2.json, whose rows name their `load_unit` and
# whose top level says `units` and `dt_s` (issue 9: fields carry their unit; every number the same).
# diagnose-*.json and diagnose-found/slow.txt: the adequacy check adds `residual_misfit_ratio`
# and `misses` to the JSON and a misfit-ratio line to the text (issue 12); every line and field
# recorded before is unchanged, checked against outputs of the previous main.
# diagnose-*.json/txt again: the catalog gains residual_strain_scale, creep_scale and
# stiffness_scale (issue 12), three more candidate rows; the verdicts and every other row are
# the same, except that the slow campaign's rejected displacement_gain reports a narrower
# interval (the leading candidates refined first changed with the catalog).
# diagnose-*.json/txt and found-extended.json again (issue 13): diagnose integrates the drops at
# 4e-5 s instead of 2e-5 s (`madlot study diagnose-step`, docs/performance.md) and the JSON says
# the step (`step_s`). The same verdicts and decisions on all three campaigns; the estimates move
# within their intervals (found: reload_stiffening 1.5961 to 1.5965, interval 1.5797..1.6119 to
# 1.5801..1.6123; slow: tertiary_creep 11.6173 both).
#   bash tests/golden/run.sh check|record
# Needs the fmpy venv of tests/python/run.sh (target/fmu-venv, or $FMU_VENV).
set -euo pipefail
mode="${1:-check}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
venv="${FMU_VENV:-target/fmu-venv}"
case "$venv" in /*) ;; *) venv="$root/$venv" ;; esac
target_dir="${CARGO_TARGET_DIR:-target}"
case "$target_dir" in /*) ;; *) target_dir="$root/$target_dir" ;; esac
cargo build --release --quiet --bin madlot
mkdir -p "$target_dir/golden"
./fmu-build --output "$target_dir/golden/NylonLine.fmu" >/dev/null
madlot="$target_dir/release/madlot"
work="$target_dir/golden/work"
rm -rf "$work" && mkdir -p "$work"
cd "$work"
m() { "$madlot" "$@" 2>/dev/null; }

m table2 --json > table2.json
m width --json > width.json
for mat in cord warp fill; do
  for h in per-step faithful; do
    m droptest --material "$mat" --history "$h" --csv "drop-$mat-$h.csv" --cycles "cycles-$mat-$h.csv" > "drop-$mat-$h.txt"
  done
done
m synth --material cord --effect reload_stiffening=1.6 --seed 7 --out found
m diagnose found --json diagnose-found.json --write-material found-extended.json > diagnose-found.txt
m synth --material cord --seed 11 --out null
m diagnose null --json diagnose-null.json > diagnose-null.txt
m synth --material cord --effect tertiary_creep=12 --slow-tests --seed 1 --out slow
m diagnose slow --json diagnose-slow.json > diagnose-slow.txt
"$venv/bin/fmpy" simulate "$target_dir/golden/NylonLine.fmu" \
  --input-file "$root/tests/python/data/stretch_release.csv" \
  --stop-time 0.5 --output-interval 0.001 --output-file fmpy-stretch.csv

files=$(find . -type f | sort)
case "$mode" in
  record)
    # shellcheck disable=SC2086
    sha256sum $files > "$root/tests/golden/expected.sha256"
    echo "golden: recorded $(wc -l < "$root/tests/golden/expected.sha256") outputs"
    ;;
  check)
    expected="$root/tests/golden/expected.sha256"
    pass=0 fail=0
    while read -r sum file; do
      if [ -f "$file" ] && [ "$(sha256sum "$file" | cut -d' ' -f1)" = "$sum" ]; then
        pass=$((pass + 1))
      else
        fail=$((fail + 1))
        echo "golden: $file differs from the recorded output" >&2
      fi
    done < "$expected"
    # An output that is new (not recorded) is a change too.
    for f in $files; do
      grep -q "  $f\$" "$expected" || { fail=$((fail + 1)); echo "golden: $f is not recorded" >&2; }
    done
    echo "golden: $pass passed, $fail failed"
    [ "$fail" = 0 ]
    ;;
  *) echo "usage: $0 check|record" >&2; exit 2 ;;
esac
