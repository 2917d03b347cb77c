#!/usr/bin/env bash
# Runs inside the demo's private network namespace (started by scripts/demo through
# scripts/netns-run): the coordinator in the background (it starts its solver processes), the
# simulator in the foreground once the coordinator is ready, optional lcm-logger; ends every child
# when the simulator ends or on Ctrl-C, and says who failed.
#   demo-inside.sh LOGDIR ROBOT LCMLOG COORDINATOR-ARGS... -- SIMULATOR-ARGS...
# The executables are taken from $SPLITMPC_BUILD (default build/).
set -u
bin=${SPLITMPC_BUILD:-build}
logs=$1 robot=$2 lcmlog=$3
shift 3
coordinator_args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do coordinator_args+=("$1"); shift; done
shift

children=()
cleanup() {
  for pid in "${children[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${children[@]}"; do wait "$pid" 2>/dev/null; done
}
trap cleanup EXIT
trap 'echo "demo: interrupted"; exit 130' INT TERM

if [ -n "$lcmlog" ]; then
  lcm-logger -f "$lcmlog" > "$logs/lcm-logger.log" 2>&1 &
  children+=($!)
  echo $! >> "$logs/pids"
fi
# A log left in LOGDIR by an earlier run goes first: the readiness check below must not read its
# "ready" line before the coordinator's redirection has emptied the file.
rm -f "$logs/simulator.json" "$logs/coordinator.json" "$logs/summary.json" "$logs/coordinator.log" "$logs/simulator.log"
# The run's shared-memory segment is /dev/shm/splitmpc_RUN-ID: an explicit id (unless the caller
# gives one) so that a segment left by a killed coordinator can be found and removed below.
run_id=demo_$$
for ((i = 0; i < ${#coordinator_args[@]}; i++)); do
  [ "${coordinator_args[$i]}" = --run-id ] && run_id=${coordinator_args[$((i + 1))]:-$run_id}
done
"$bin/coordinator/splitmpc_coordinator" --robot "$robot" --log-dir "$logs" --summary "$logs/coordinator.json" \
  --run-id "$run_id" "${coordinator_args[@]}" \
  > "$logs/coordinator.log" 2>&1 &
coordinator=$!
children+=($coordinator)
echo $coordinator >> "$logs/pids"
# The MPC's start-up (cold solves, ADMM to convergence) comes before the first state.
for _ in $(seq 1200); do
  grep -q "splitmpc_coordinator: ready" "$logs/coordinator.log" 2>/dev/null && break
  kill -0 $coordinator 2>/dev/null || break
  sleep 0.1
done
if ! grep -q "splitmpc_coordinator: ready" "$logs/coordinator.log" 2>/dev/null; then
  tail -n 5 "$logs/coordinator.log"
  echo "demo: the coordinator did not get ready (see $logs/coordinator.log)"
  exit 1
fi
grep -E "^  solver |start-up" "$logs/coordinator.log" || true

"$bin/simulator/splitmpc_simulator" --robot "$robot" --summary "$logs/simulator.json" "$@" > "$logs/simulator.log" 2>&1 &
simulator=$!
echo $simulator >> "$logs/pids"
wait $simulator
sim_rc=$?

coordinator_alive=1 coordinator_rc=0
if ! kill -0 $coordinator 2>/dev/null; then
  coordinator_alive=0
  wait $coordinator
  coordinator_rc=$?
fi
cleanup
children=()
# What a killed process could not clean up: its solver processes end by themselves
# (PR_SET_PDEATHSIG), a coordinator's segment stays; remove it and say so.
# The pattern is anchored on the solver as the command itself (argv[0]), so that a shell or a tool
# whose command line merely mentions the solver and the run id is not taken for one.
solver_pattern="^[^ ]*splitmpc_subsystem_solver .*--run-id $run_id( |$)"
for _ in $(seq 50); do
  pgrep -f "$solver_pattern" >/dev/null || break
  sleep 0.1
done
if pgrep -f "$solver_pattern" >/dev/null; then
  echo "demo: solver processes of run $run_id outlived their coordinator; killing them"
  pkill -KILL -f "$solver_pattern" || true
fi
if [ -e "/dev/shm/splitmpc_$run_id" ]; then
  rm -f "/dev/shm/splitmpc_$run_id"
  echo "demo: removed the shared-memory segment /dev/shm/splitmpc_$run_id left by the coordinator"
fi
signal_name() { kill -l "$1" 2>/dev/null || echo "$1"; }

# The simulator's closing summary, then the coordinator's.
grep -v '^$' "$logs/simulator.log" | tail -n 12
grep -E "states received|MPC cycles|solver processes ended" "$logs/coordinator.log"
# The run's summary: the issue's keys at the top, both processes' summaries below.
value() {  # FILE KEY: the value of "KEY" in one of our flat JSON files, null if absent
  local v=""
  [ -f "$1" ] && v=$(grep -oE "^  \"$2\": [^,]*" "$1" | head -n 1 | sed -E 's/^  "[^"]+": //')
  echo "${v:-null}"
}
sim_json=$logs/simulator.json coord_json=$logs/coordinator.json
{
  echo "{"
  echo "  \"fell\": $(value "$sim_json" fell),"
  echo "  \"mean_velocity\": $(value "$sim_json" mean_velocity),"
  echo "  \"commanded_velocity\": $(value "$coord_json" commanded_velocity),"
  echo "  \"cycle_p50_ms\": $(value "$coord_json" cycle_p50_ms),"
  echo "  \"cycle_p99_ms\": $(value "$coord_json" cycle_p99_ms),"
  echo "  \"deadline_misses\": $(value "$coord_json" deadline_misses),"
  echo "  \"residual_mean\": $(value "$coord_json" residual_mean),"
  echo "  \"ee_rms_error_m\": $(value "$coord_json" ee_rms_error_m),"
  echo "  \"simulator\": $( [ -f "$sim_json" ] && sed 's/^/  /' "$sim_json" | sed '1s/^  //' || echo null),"
  echo "  \"coordinator\": $( [ -f "$coord_json" ] && sed 's/^/  /' "$coord_json" | sed '1s/^  //' || echo null)"
  echo "}"
} > "$logs/summary.json"
echo "demo summary: fell $(value "$sim_json" fell); mean velocity $(value "$sim_json" mean_velocity) m/s" \
  "(commanded $(value "$coord_json" commanded_velocity)); MPC cycle p50 $(value "$coord_json" cycle_p50_ms) ms," \
  "p99 $(value "$coord_json" cycle_p99_ms) ms, $(value "$coord_json" deadline_misses) over the period;" \
  "ADMM residual mean $(value "$coord_json" residual_mean); end-effector RMS error $(value "$coord_json" ee_rms_error_m) m;" \
  "$logs/summary.json"

if [ $coordinator_alive = 0 ]; then
  if [ $coordinator_rc -gt 128 ]; then
    echo "demo: the coordinator was killed by signal $((coordinator_rc - 128)) (SIG$(signal_name $((coordinator_rc - 128)))) before the simulator ended; see $logs/coordinator.log"
  else
    echo "demo: the coordinator ended (exit code $coordinator_rc) before the simulator; see $logs/coordinator.log"
  fi
  exit 1
fi
case $sim_rc in
  0) ;;
  2) echo "demo: the simulator stopped: no command answered its state (see $logs/simulator.log)" ;;
  3) echo "demo: the simulator stopped: MuJoCo reported an unstable simulation (see $logs/simulator.log)" ;;
  *) if [ $sim_rc -gt 128 ]; then
       echo "demo: the simulator was killed by signal $((sim_rc - 128)) (SIG$(signal_name $((sim_rc - 128)))); the coordinator and its solvers were stopped (see $logs/simulator.log)"
     else
       echo "demo: the simulator exited with code $sim_rc (see $logs/simulator.log)"
     fi ;;
esac
exit $sim_rc
