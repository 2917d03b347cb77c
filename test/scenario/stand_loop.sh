#!/usr/bin/env bash
# Scenario: the demo's process set (simulator + coordinator in stand mode, real processes over LCM
# udpm inside a private network namespace) runs 2 s in lockstep with pushes; every state is
# answered exactly once, both processes end cleanly, and none outlives the run. Then 2 s in real
# time with states published at 500 Hz (the simulator's shipped rate): the coordinator answers one
# state per 20 ms control period, the first of each (at most 101 commands for 2 s; without the
# period it would answer all ~1000), and at least 50 (a bound far below the 100 of an idle machine:
# the stand controller answers within microseconds, so only a stalled machine could miss periods).
#   stand_loop.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
cd "$src"
SPLITMPC_BUILD=$build scripts/netns-run bash scripts/lib/demo-inside.sh "$logs" quadruped "" --mode stand -- \
  --duration 2 --seed 3 --clock lockstep > "$logs/out.txt" 2>&1 || { cat "$logs/out.txt"; exit 1; }
cat "$logs/out.txt"
fail() { echo "FAILED: $*"; exit 1; }
# 2 s at a 0.02 s control period: 100 states, each answered exactly once.
grep -q "published 100 states; received 100 commands (100 accepted, 0 refused, 0 late)" "$logs/out.txt" \
  || fail "not every state was answered once"
grep -q "splitmpc_coordinator: 100 states received, 100 commands sent, 0 states refused" "$logs/out.txt" \
  || fail "coordinator summary"
grep -q "ended: completed" "$logs/out.txt" || fail "simulator did not complete"
# The launcher ends its children before it returns: none of the pids it started may remain.
[ -s "$logs/pids" ] || fail "the launcher recorded no pids"
while read -r pid; do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid ($(tr '\0' ' ' < /proc/$pid/cmdline)) outlived the run"; fi
done < "$logs/pids"

rt=$logs/realtime
mkdir -p "$rt"
SPLITMPC_BUILD=$build scripts/netns-run bash scripts/lib/demo-inside.sh "$rt" quadruped "" --mode stand -- \
  --duration 2 --seed 3 --clock realtime --state-rate 500 > "$rt/out.txt" 2>&1 || { cat "$rt/out.txt"; exit 1; }
cat "$rt/out.txt"
line=$(grep "splitmpc_coordinator: [0-9]* states received" "$rt/out.txt") || fail "real time: no coordinator summary"
received=$(echo "$line" | grep -oE "[0-9]+ states received" | awk '{print $1}')
sent=$(echo "$line" | grep -oE "[0-9]+ commands sent" | awk '{print $1}')
early=$(echo "$line" | grep -oE "[0-9]+ before their control period" | awk '{print $1}')
[ "$received" -ge 500 ] || fail "real time: only $received states received at 500 Hz"
[ "$sent" -le 101 ] || fail "real time: $sent commands for 2 s (expected one per 20 ms period, at most 101)"
[ "$sent" -ge 50 ] || fail "real time: only $sent commands for 2 s"
[ "$early" -ge 300 ] || fail "real time: only $early states counted before their period"
while read -r pid; do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid outlived the real-time run"; fi
done < "$rt/pids"
echo "stand loop: passed"
