#!/usr/bin/env bash
# Runs inside the demo's private network namespace (started by scripts/demo through
# scripts/netns-run): the coordinator in the background, the simulator in the foreground, optional
# lcm-logger; ends every child when the simulator ends or on Ctrl-C, and says who failed.
#   demo-inside.sh LOGDIR ROBOT LCMLOG -- SIMULATOR-ARGS...
# The executables are taken from $SPLITMPC_BUILD (default build/).
set -u
bin=${SPLITMPC_BUILD:-build}
logs=$1 robot=$2 lcmlog=$3
shift 4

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
"$bin/coordinator/splitmpc_coordinator" --robot "$robot" --mode stand > "$logs/coordinator.log" 2>&1 &
coordinator=$!
children+=($coordinator)
echo $coordinator >> "$logs/pids"

"$bin/simulator/splitmpc_simulator" --robot "$robot" "$@" > "$logs/simulator.log" 2>&1 &
simulator=$!
echo $simulator >> "$logs/pids"
wait $simulator
sim_rc=$?

coordinator_alive=1
kill -0 $coordinator 2>/dev/null || coordinator_alive=0
cleanup
children=()

# The simulator's closing summary, then the coordinator's.
grep -v '^$' "$logs/simulator.log" | tail -n 12
tail -n 1 "$logs/coordinator.log"
if [ $coordinator_alive = 0 ]; then
  echo "demo: the coordinator ended before the simulator; see $logs/coordinator.log"
  exit 1
fi
case $sim_rc in
  0) ;;
  2) echo "demo: the simulator stopped: no command answered its state (see $logs/simulator.log)" ;;
  3) echo "demo: the simulator stopped: MuJoCo reported an unstable simulation (see $logs/simulator.log)" ;;
  *) echo "demo: the simulator exited with code $sim_rc (see $logs/simulator.log)" ;;
esac
exit $sim_rc
