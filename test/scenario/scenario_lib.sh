# Shared by the scenario scripts that run the demo's process set through scripts/lib/demo-inside.sh
# (test/scenario/mpc_loop.sh, test/teleop/session.sh); sourced, needs `fail`.
#
# check_run NAME DIR RUN_ID STATES: after a lockstep run whose launcher output is DIR/out.txt (logs
# in DIR): every one of STATES states answered exactly once, the simulator completed, the
# coordinator shut its solvers down, its segment /dev/shm/splitmpc_RUN_ID is gone, at least one
# solver was started, and no pid the launcher or the coordinator started outlived the run.
check_run() {
  local name=$1 dir=$2 id=$3 states=$4
  grep -q "published $states states; received $states commands ($states accepted, 0 refused, 0 late)" "$dir/out.txt" \
    || fail "$name: not every state was answered once"
  grep -q "splitmpc_coordinator: $states states received, $states commands sent, 0 states refused" "$dir/out.txt" \
    || fail "$name: coordinator summary"
  grep -q "ended: completed" "$dir/out.txt" || fail "$name: simulator did not complete"
  grep -q "splitmpc_coordinator: solver processes ended, segment removed" "$dir/out.txt" || fail "$name: shutdown line"
  [ ! -e "/dev/shm/splitmpc_$id" ] || fail "$name: segment /dev/shm/splitmpc_$id left behind"
  # The solver pids the coordinator printed, and every pid the launcher started, must be gone.
  grep -oE "^  solver [a-z_]+: pid [0-9]+" "$dir/coordinator.log" | awk '{print $4}' >> "$dir/pids"
  [ "$(grep -cE '^  solver ' "$dir/coordinator.log")" -ge 1 ] || fail "$name: no solver process was started"
  while read -r pid; do
    if kill -0 "$pid" 2>/dev/null; then fail "$name: process $pid ($(tr '\0' ' ' < /proc/$pid/cmdline)) outlived the run"; fi
  done < "$dir/pids"
}
