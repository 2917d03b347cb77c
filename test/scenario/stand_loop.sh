#!/usr/bin/env bash
# Scenario: the demo's process set (simulator + coordinator in stand mode, real processes over LCM
# udpm inside a private network namespace) runs 2 s in lockstep with pushes; every state is
# answered exactly once, both processes end cleanly, and none outlives the run.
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
echo "stand loop: passed"
