#!/usr/bin/env bash
# NylonLine.fmu under valgrind's memcheck, loaded by a small C host (tests/memcheck/host.c) as an
# importer loads it: instances made and freed, a line's whole life (loading, slack, rupture),
# states got, set, serialized, corrupted and refused, the logger with a 20 000-character
# message, bad calls. Passes with zero memcheck errors and zero bytes definitely or indirectly
# lost. Then, without valgrind, a long run in one instance: its peak memory must not grow with
# the number of communication steps.
#
#   bash tests/memcheck/run.sh          the short version (CI): 20 instances, 5 000 steps
#   bash tests/memcheck/run.sh full     1000 instances under memcheck; 1 000 000 steps
set -euo pipefail
cd "$(dirname "$0")/../.."
mode="${1:-short}"
case "$mode" in
  short) instances=20; steps=5000; long=100000 ;;
  full) instances=1000; steps=20000; long=1000000 ;;
  *) echo "usage: tests/memcheck/run.sh [short|full]" >&2; exit 2 ;;
esac
command -v valgrind >/dev/null || { echo "tests/memcheck: valgrind is not installed" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
./fmu-build --output "$work/NylonLine.fmu" >/dev/null
(cd "$work" && mkdir fmu && cd fmu && unzip -q ../NylonLine.fmu)
lib="$work/fmu/binaries/linux64/NylonLine.so"
guid=$(grep -o 'guid="[^"]*"' "$work/fmu/modelDescription.xml" | head -1 | cut -d'"' -f2)
uri="file://$work/fmu/resources"
cc -O1 -g -Wall -Wextra -o "$work/host" tests/memcheck/host.c -ldl

start=$(date +%s)
valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --log-file="$work/memcheck.log" \
  "$work/host" "$lib" "$guid" "$uri" "$instances" "$steps" || {
  status=$?
  cat "$work/memcheck.log" >&2
  echo "tests/memcheck: the host failed under memcheck (exit $status)" >&2
  exit 1
}
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|in use at exit|total heap usage" "$work/memcheck.log" \
  | sed 's/^==[0-9]*== /memcheck: /'
echo "memcheck: $instances instances, $steps steps in one, $(( $(date +%s) - start )) s"

# Peak memory of a long run against a run a tenth as long (native, no valgrind): the same
# within 1 MB, or the unit holds something per step.
peak() { /usr/bin/time -f "%M" "$work/host" "$lib" "$guid" "$uri" 1 "$1" 2>&1 >/dev/null | tail -1; }
short_kb=$(peak $((long / 10)))
long_kb=$(peak "$long")
echo "memory: peak $short_kb kB after $((long / 10)) steps, $long_kb kB after $long steps"
if [ $((long_kb - short_kb)) -gt 1024 ]; then
  echo "tests/memcheck: memory grows with the steps" >&2
  exit 1
fi
echo "memcheck: passed"
