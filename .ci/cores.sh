#!/usr/bin/env bash
# How busy the cores are while something runs (docs/performance.md, "The test suite"): every
# 2 s, from /proc/stat, one line of: seconds since the start, busy cores, cores in niced user
# time (the fuzz build at nice 19), idle cores. Until killed.
#   bash .ci/cores.sh OUT & pid=$!; bash .ci/run; kill $pid
set -euo pipefail
out="${1:?usage: .ci/cores.sh OUT}"
hz=$(getconf CLK_TCK)
read_stat() { read -r _ user nice system idle iowait irq softirq steal _ < /proc/stat; }
read_stat
p_busy=$((user + nice + system + irq + softirq + steal)) p_nice=$nice p_idle=$((idle + iowait))
start=$(date +%s)
: > "$out"
while sleep 2; do
  read_stat
  busy=$((user + nice + system + irq + softirq + steal)) idle_all=$((idle + iowait))
  awk -v t=$(($(date +%s) - start)) -v b=$((busy - p_busy)) -v n=$((nice - p_nice)) \
    -v i=$((idle_all - p_idle)) -v el=$((2 * hz)) \
    'BEGIN { printf "%d %.2f %.2f %.2f\n", t, b / el, n / el, i / el }' >> "$out"
  p_busy=$busy p_nice=$nice p_idle=$idle_all
done
