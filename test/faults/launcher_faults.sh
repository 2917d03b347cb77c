#!/usr/bin/env bash
# faults.launcher_process_dies (issue 10, item 3): the demo's process set (scripts/lib/demo-inside.sh:
# coordinator + its solver processes + simulator, centralized trot, lockstep) loses one process to
# SIGKILL mid-run; the launcher must end the rest, say which process failed and why, and leave no
# process and no shared-memory segment behind.
#   simulator killed   -> "the simulator was killed by signal 9 (SIGKILL)"; coordinator and solvers stopped
#   coordinator killed -> the simulator stops (no command within its lockstep timeout, 5 s), the
#                         launcher says "the coordinator was killed by signal 9 (SIGKILL)", the solvers
#                         end by PR_SET_PDEATHSIG and the launcher removes the segment the killed
#                         coordinator could not remove.
#   launcher_faults.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src=$1 build=$2
cd "$src"
export SPLITMPC_BUILD=$build OPENBLAS_NUM_THREADS=1
fail() { echo "FAILED: $*"; [ -n "${logs:-}" ] && { echo "--- launcher output"; cat "$logs/out.txt"; }; exit 1; }
alive() { kill -0 "$1" 2>/dev/null && ! grep -q '^State:.*Z' "/proc/$1/status" 2>/dev/null; }

for victim in simulator coordinator; do
  logs=$(mktemp -d)
  run_id=lf_$$_$victim
  # Inside its own network namespace: demo-inside.sh LOGDIR ROBOT LCMLOG COORDINATOR-ARGS -- SIMULATOR-ARGS
  scripts/netns-run bash scripts/lib/demo-inside.sh "$logs" quadruped "" --mode centralized --gait trot \
    --velocity 0.3,0 --run-id "$run_id" -- --duration 60 --seed 1 > "$logs/out.txt" 2>&1 &
  launcher=$!
  # Wait until the simulator runs (second pid in the pids file) and has answered states.
  started() { [ "$(cat "$logs/pids" 2>/dev/null | wc -l)" -ge 2 ]; }
  for _ in $(seq 600); do started && break; sleep 0.1; done
  started || fail "$victim: the run did not start"
  coordinator=$(sed -n 1p "$logs/pids") simulator=$(sed -n 2p "$logs/pids")
  sleep 2
  alive "$simulator" || fail "$victim: the simulator ended before the fault"
  solvers=$(pgrep -f "splitmpc_subsystem_solver.*--run-id $run_id( |$)" | tr '\n' ' ')
  [ -n "$solvers" ] || fail "$victim: no solver process found for run $run_id"
  [ -e "/dev/shm/splitmpc_$run_id" ] || fail "$victim: no segment /dev/shm/splitmpc_$run_id during the run"
  t0=$(date +%s.%N)
  if [ $victim = simulator ]; then kill -KILL "$simulator"; else kill -KILL "$coordinator"; fi
  # The launcher ends within 20 s (the coordinator case waits out the simulator's 5 s lockstep timeout).
  for _ in $(seq 200); do alive $launcher || break; sleep 0.1; done
  alive $launcher && { kill -TERM $launcher; fail "$victim: the launcher did not end within 20 s"; }
  wait $launcher
  rc=$?
  t1=$(date +%s.%N)
  [ $rc -ne 0 ] || fail "$victim: the launcher exited 0 after a killed $victim"
  grep -q "the $victim was killed by signal 9 (SIGKILL)" "$logs/out.txt" || fail "$victim: the launcher did not say that the $victim was killed"
  for pid in $coordinator $simulator $solvers; do
    alive "$pid" && fail "$victim: process $pid is still running"
  done
  pgrep -f -- "--run-id $run_id( |$)" >/dev/null && fail "$victim: a process of run $run_id is still running"
  [ -e "/dev/shm/splitmpc_$run_id" ] && fail "$victim: segment /dev/shm/splitmpc_$run_id left behind"
  echo "$victim killed: launcher exit $rc after $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s; said: $(grep -m1 "was killed" "$logs/out.txt")"
  grep "removed the shared-memory segment" "$logs/out.txt" || true
  rm -rf "$logs"
  logs=""
done
echo "launcher faults: passed"
