#!/usr/bin/env bash
# Scenario (label operator): the keyboard controller driven through a pseudo-terminal against the
# coordinator (distributed, front/hind) and the simulator in lockstep, 8.5 s simulated, seed 3 pushes,
# all three in one private network namespace. The driver (session_driver.cpp) types at simulated
# times (the last ROBOT_STATE's), so the keys land at the same point of the run on any machine:
#   0.5 s  1      start: trot (the run begins in the MPC's stand gait)
#   1.5 s  www    forward 0.3 m/s
#   3.0 s  ww     forward 0.5 m/s
#   4.5 s  jjjjj  turn left, 0.5 rad/s, still at 0.5 m/s
#   6.0 s  space  stop (velocity and yaw rate 0)
#   7.5 s  3      crawl (in place)
#   8.5 s  q      quit (the teleop sends a stop and restores the terminal)
# Checks, per phase (from its key to the next):
#   USER_COMMAND: every message from 0.1 s after the key carries the phase's command exactly (the
#     teleop publishes within milliseconds of a key; 0.1 s simulated is 5 lockstep cycles, each a
#     distributed MPC solve), at least 2 per phase, and no gap over 0.25 s of wall-clock time
#     between two messages (the teleop repeats its command at 10 Hz; a lockstep run's simulated
#     time runs faster or slower than the wall clock with the machine, so a phase's message count
#     is not fixed);
#   the coordinator's accepted commands (its "user command taken" lines): each phase's command
#     taken within [-0.02, 0.1] s of its key (one 20 ms cycle before: the coordinator logs the
#     last state it answered), no other command taken, none refused;
#   the robot's measured base velocity (the coordinator's joints.csv, base frame) averaged over the
#     phase from SETTLE s after its key: forward within VX_TOL m/s and yaw rate within WZ_TOL rad/s
#     of the command (values and reasons below);
#   no fall; every state answered once and no process or segment left (scenario_lib.sh check_run);
#   the teleop left on q with exit code 0 and the terminal restored (the driver).
#   session.sh SOURCE_DIR BUILD_DIR [KEEP_DIR [realtime [ROBOT [STRETCH]]]]
# KEEP_DIR: the run's logs and CSV files are copied there ('' for none). `realtime`: the live
# session, the simulator paced by the wall clock (a measurement, not in ctest: the checks are the
# same except that states published between control periods are not answered), for ROBOT
# (default quadruped) with every key time multiplied by STRETCH (default 1; 2.35 makes it 20 s);
# it ends with the coordinator's cycle p50 and p99 and its deadline misses.
set -euo pipefail
src=$1 build=$2 keep=${3:-} clock=${4:-lockstep} robot=${5:-quadruped} stretch=${6:-1}
case $clock in lockstep|realtime) ;; *) echo "session.sh: clock '$clock' (expected lockstep or realtime)"; exit 2 ;; esac
logs=$(mktemp -d)
trap '[ -z "$keep" ] || cp -r "$logs/." "$keep/"; rm -rf "$logs"' EXIT
cd "$src"
fail() { echo "FAILED: $*"; exit 1; }
# shellcheck source=../scenario/scenario_lib.sh
source "$src/test/scenario/scenario_lib.sh"

# Tracking tolerances over a phase's window (from SETTLE after the key to the next key: 0.5 to
# 1.0 s, about one to one and a half trot periods of 0.74 s at 1.35 Hz): the base's forward
# velocity swings within a step and the seeded pushes (up to 30 N for 0.1 s, one every 2 s) knock it
# about, so the window mean is held to 0.1 m/s (a third of the smallest nonzero command) and the
# yaw rate to 0.15 rad/s (30 % of the turn's 0.5 rad/s). The MPC follows a step in the command
# without a ramp and brakes from 0.5 m/s over most of a second, so the stop phase lasts 1.5 s: its
# window (1 s) is mostly standing still.
SETTLE=0.5 VX_TOL=0.1 WZ_TOL=0.15
# phase: key time, end, forward velocity, yaw rate, gait
phases=$(awk -v s="$stretch" '{ printf "%g %g %s %s %s\n", $1 * s, $2 * s, $3, $4, $5 }' <<'PHASES'
0.5 1.5 0 0 trot
1.5 3.0 0.3 0 trot
3.0 4.5 0.5 0 trot
4.5 6.0 0.5 0.5 trot
6.0 7.5 0 0 trot
7.5 8.5 0 0 crawl
PHASES
)
at() { awk -v t="$1" -v s="$stretch" 'BEGIN { printf "%g", t * s }'; }
end=$(at 8.5)

dir=$logs/session id=operator_session_$$
mkdir -p "$dir"
# Inside one namespace: the driver (which starts the teleop) in the background, the launcher of
# coordinator and simulator in the foreground; then the driver's verdict.
SPLITMPC_BUILD=$build scripts/netns-run bash -c '
  dir=$1 build=$2 id=$3 robot=$4 clock=$5 end=$6
  shift 6
  "$build/test/teleop/splitmpc_test_teleop_session_driver" "$dir" "$end" "$build/teleop/splitmpc_teleop" \
    --robot "$robot" --gait stand -- "$@" > "$dir/driver.txt" 2>&1 &
  driver=$!
  bash scripts/lib/demo-inside.sh "$dir" "$robot" "" --run-id "$id" --joint-csv "$dir/joints.csv" \
    --mode distributed --gait stand --velocity 0,0 -- --duration "$end" --seed 3 --clock "$clock" > "$dir/out.txt" 2>&1
  launcher=$?
  wait $driver
  driver_rc=$?
  echo "launcher exit $launcher, driver exit $driver_rc" >> "$dir/out.txt"
  [ $launcher = 0 ] && [ $driver_rc = 0 ]' session "$dir" "$build" "$id" "$robot" "$clock" "$end" \
  "$(at 0.5)=1" "$(at 1.5)=www" "$(at 3.0)=ww" "$(at 4.5)=jjjjj" "$(at 6.0)= " "$(at 7.5)=3" \
  || { cat "$dir/out.txt" "$dir/driver.txt" 2>/dev/null; fail "session: launcher or driver failed"; }
cat "$dir/out.txt" "$dir/driver.txt"
if [ "$clock" = lockstep ]; then
  check_run session "$dir" "$id" 425
else
  grep -q "ended: completed" "$dir/out.txt" || fail "session: simulator did not complete"
  grep -q "splitmpc_coordinator: solver processes ended, segment removed" "$dir/out.txt" || fail "session: shutdown line"
  [ ! -e "/dev/shm/splitmpc_$id" ] || fail "session: segment left behind"
fi
teleop_pid=$(grep -oE "teleop pid [0-9]+" "$dir/driver.txt" | awk '{print $3}')
[ -n "$teleop_pid" ] || fail "session: the driver did not report the teleop's pid"
! kill -0 "$teleop_pid" 2>/dev/null || fail "session: the teleop (pid $teleop_pid) outlived the run"
grep -q "fell: no." "$dir/out.txt" || fail "session: the robot fell"
if grep -q "user command refused" "$dir/coordinator.log"; then fail "session: the coordinator refused a user command"; fi
grep -qE "user commands taken, 0 refused" "$dir/out.txt" || fail "session: the coordinator's summary of user commands"

# USER_COMMAND messages, per phase.
echo "$phases" | awk -v csv="$dir/user_commands.csv" '
  BEGIN { FS = " " }
  { t0[NR] = $1; t1[NR] = $2; vx[NR] = $3; wz[NR] = $4; g[NR] = $5; n = NR }
  END {
    FS = ","; bad = 0; last_wall = -1; max_gap = 0
    while ((getline line < csv) > 0) {
      if (line ~ /^sim_time/) continue
      split(line, f, ",")
      if (last_wall >= 0 && f[8] - last_wall > max_gap) max_gap = f[8] - last_wall
      last_wall = f[8]
      for (k = 1; k <= n; ++k) if (f[1] >= t0[k] + 0.1 && f[1] < t1[k]) {
        ++count[k]
        if (f[2] - vx[k] > 1e-9 || vx[k] - f[2] > 1e-9 || f[3] != 0 || f[4] - wz[k] > 1e-9 || wz[k] - f[4] > 1e-9 || f[6] != g[k]) {
          if (++bad <= 5) print "USER_COMMAND at sim time " f[1] " s: " line " (expected " vx[k] ", 0, " wz[k] ", " g[k] ")"
        }
      }
    }
    for (k = 1; k <= n; ++k) {
      printf "USER_COMMAND phase %s-%s s (%s m/s, %s rad/s, %s): %d messages\n", t0[k], t1[k], vx[k], wz[k], g[k], count[k]
      if (count[k] < 2) bad = 1
    }
    printf "USER_COMMAND: largest wall-clock gap between two messages %.3f s (10 Hz repeat; at most 0.25 s)\n", max_gap
    if (max_gap > 0.25) bad = 1
    exit bad > 0
  }' || fail "session: the USER_COMMAND messages do not follow the key sequence"

# The coordinator's accepted commands.
grep "user command taken" "$dir/coordinator.log" > "$dir/taken.txt" || fail "session: the coordinator took no user command"
cat "$dir/taken.txt"
echo "$phases" | awk -v taken="$dir/taken.txt" '
  { t0[NR] = $1; vx[NR] = $3; wz[NR] = $4; g[NR] = $5; n = NR }
  END {
    bad = 0
    while ((getline line < taken) > 0) {
      match(line, /sim time [-0-9.e]+ s/); t = substr(line, RSTART + 9, RLENGTH - 11) + 0
      match(line, /velocity [-0-9.e]+, [-0-9.e]+ m/); split(substr(line, RSTART + 9, RLENGTH - 11), v, ", ")
      match(line, /yaw rate [-0-9.e]+ rad/); w = substr(line, RSTART + 9, RLENGTH - 13) + 0
      match(line, /gait .[a-z]+./); gait = substr(line, RSTART + 6, RLENGTH - 7)
      phase = 0
      for (k = 1; k <= n; ++k) if (t >= t0[k] - 0.02 && t <= t0[k] + 0.1) phase = k
      if (phase == 0) {
        # Before the first key: the initial command (stand, 0); anything else is not in the sequence.
        if (t < t0[1] - 0.02 && gait == "stand" && v[1] == 0 && w == 0) continue
        print "taken outside a key window: " line; bad = 1; continue
      }
      last_v[phase] = v[1]; last_w[phase] = w; last_g[phase] = gait; seen[phase] = t
    }
    for (k = 1; k <= n; ++k) {
      if (!(k in seen)) { print "phase " k ": no command taken within [-0.02, 0.1] s of the key at " t0[k] " s"; bad = 1; continue }
      ok = (last_v[k] - vx[k]) ^ 2 < 1e-18 && (last_w[k] - wz[k]) ^ 2 < 1e-18 && last_g[k] == g[k]
      printf "coordinator: phase %s s: took %s m/s, %s rad/s, %s at sim time %s s%s\n", t0[k], last_v[k], last_w[k], last_g[k], seen[k], ok ? "" : " (NOT the phase command)"
      if (!ok) bad = 1
    }
    exit bad
  }' || fail "session: the coordinator's accepted commands do not follow the key sequence"

# The measured base velocity (joints.csv: base_vx, base_wz in the base frame), per phase window.
echo "$phases" | awk -v csv="$dir/joints.csv" -v settle=$SETTLE -v vtol=$VX_TOL -v wtol=$WZ_TOL '
  { t0[NR] = $1; t1[NR] = $2; vx[NR] = $3; wz[NR] = $4; n = NR }
  END {
    FS = ","; bad = 0
    while ((getline line < csv) > 0) {
      split(line, f, ",")
      if (f[1] == "cycle") { for (c = 1; c in f; ++c) col[f[c]] = c; continue }
      t = f[col["sim_time_s"]]
      for (k = 1; k <= n; ++k) if (t >= t0[k] + settle && t < t1[k]) {
        ++m[k]; sv[k] += f[col["base_vx"]]; sw[k] += f[col["base_wz"]]
      }
    }
    if (!("base_vx" in col)) { print "joints.csv has no base_vx column"; exit 1 }
    for (k = 1; k <= n; ++k) {
      if (m[k] < 10) { print "phase " t0[k] ": only " m[k] " cycles"; bad = 1; continue }
      mv = sv[k] / m[k]; mw = sw[k] / m[k]
      okv = (mv - vx[k]) ^ 2 <= vtol ^ 2; okw = (mw - wz[k]) ^ 2 <= wtol ^ 2
      printf "measured: phase %s-%s s (window from %.1f s, %d cycles): forward %.3f m/s (command %s, tolerance %s), yaw rate %.3f rad/s (command %s, tolerance %s)%s\n",
             t0[k], t1[k], t0[k] + settle, m[k], mv, vx[k], vtol, mw, wz[k], wtol, okv && okw ? "" : "  NOT MET"
      if (!(okv && okw)) bad = 1
    }
    exit bad
  }' || fail "session: the robot did not follow the commands within the tolerances"
grep -q "left on q with exit code 0, terminal restored" "$dir/driver.txt" || fail "session: the teleop did not leave cleanly"
[ "$clock" = lockstep ] || grep -E "MPC cycles, cycle p50" "$dir/coordinator.log"
echo "operator session: passed ($robot, $clock, ${end} s)"
