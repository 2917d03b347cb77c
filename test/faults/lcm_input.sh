#!/usr/bin/env bash
# Faults: bad LCM input never reaches the solver and never stops the coordinator. The coordinator
# (centralized MPC, N = 10, its solver process, udpm inside a private network namespace) receives
# for 2 s what splitmpc_lcm_probe --garbage publishes: seeded random robot states and user commands
# (states of random sizes; valid user commands) and undecodable packets
# (random bytes, truncated encodings). It must refuse or drop all of them, count them, keep running,
# and end cleanly on SIGTERM with its solver gone and its segment removed.
#   lcm_input.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
cd "$src"
id=faults_lcm_$$
cat > "$logs/run.sh" <<RUN
set -u
"$build/coordinator/splitmpc_coordinator" --mode centralized --nodes 10 --run-id $id > "$logs/coordinator.log" 2>&1 &
c=\$!
for _ in \$(seq 600); do grep -q "splitmpc_coordinator: ready" "$logs/coordinator.log" && break; sleep 0.1; done
"$build/lcmtypes/splitmpc_lcm_probe" --rate 50 --duration 2 --seed 5 --garbage > "$logs/probe.log" 2>&1
alive=0; kill -0 \$c 2>/dev/null && alive=1
kill -TERM \$c; wait \$c; rc=\$?
echo "alive \$alive rc \$rc" > "$logs/result"
RUN
scripts/netns-run bash "$logs/run.sh"
cat "$logs/coordinator.log"
fail() { echo "FAILED: $*"; exit 1; }
read -r _ alive _ rc < "$logs/result"
[ "$alive" = 1 ] || fail "the coordinator died under bad input"
[ "$rc" = 0 ] || fail "the coordinator exited with $rc"
summary=$(grep "states received" "$logs/coordinator.log") || fail "no summary line"
echo "$summary"
# 2 s at 50 Hz: ~100 random states (all refused: random sizes or values) and ~200 undecodable packets.
received=$(echo "$summary" | grep -oE "[0-9]+ states received" | awk '{print $1}')
refused=$(echo "$summary" | grep -oE "[0-9]+ states refused" | awk '{print $1}')
sent=$(echo "$summary" | grep -oE "[0-9]+ commands sent" | awk '{print $1}')
garbage=$(echo "$summary" | grep -oE "[0-9]+ undecodable packets dropped" | awk '{print $1}')
user_taken=$(echo "$summary" | grep -oE "[0-9]+ user commands taken" | awk '{print $1}')
user_refused=$(echo "$summary" | grep -oE "[0-9]+ refused, [0-9]+ undecodable" | awk '{print $1}')
[ "$received" -ge 50 ] || fail "only $received states received"
[ "$sent" = 0 ] || fail "$sent commands sent for random states"
[ "$refused" -ge 50 ] || fail "only $refused states refused"
[ "$garbage" -ge 100 ] || fail "only $garbage undecodable packets counted"
# The probe's user commands are valid samples (taken; bad ones are refused in the unit tests);
# every one that decoded was either taken or refused.
[ $((user_taken + user_refused)) -ge 50 ] || fail "only $user_taken + $user_refused user commands handled"
grep -q "solver processes ended, segment removed" "$logs/coordinator.log" || fail "shutdown line"
[ ! -e "/dev/shm/splitmpc_$id" ] || fail "segment left behind"
echo "lcm input faults: passed"
