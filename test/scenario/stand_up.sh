#!/usr/bin/env bash
# Scenario: the shipped maneuvers through the demo's process set (simulator, coordinator,
# centralized solver process; lockstep, no pushes), each run for its length and 1 s, as
# scripts/demo --maneuver runs it:
#   stand_up (config/maneuvers/stand_up.yaml): the quadruped rears onto its hind feet, holds the
#     upright pose stepping in place, walks forward on them and stops. Fails unless the base ends
#     at least 0.5 m ahead of where it was when the walk began (the first phase with a velocity)
#     and the trunk ends at least hold_pitch nose-up;
#   stand_up_and_down: the same rearing and hold, then back down onto four feet. Fails unless the
#     run ends standing (|pitch| and |roll| within 0.1 rad, the base at least 0.3 m up; nominal
#     0.38 m).
# Both fail on a fall (the file's fall_tilt, or the trunk on the floor), on less than 3 s in one
# stretch at least the file's hold_pitch (1.2 rad) nose-up, if a state is not answered once, or if
# the coordinator's summary does not name the maneuver (and no gait).
#   stand_up.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
cd "$src"
fail() { echo "FAILED: $*"; exit 1; }
# shellcheck source=scenario_lib.sh
source "$src/test/scenario/scenario_lib.sh"
# shellcheck source=../../scripts/lib/maneuver.sh
source "$src/scripts/lib/maneuver.sh"

run_maneuver() {  # NAME: runs it into $logs/NAME; sets hold, duration
  local name=$1 file=config/maneuvers/$1.yaml dir=$logs/$1 id=scenario_$1_$$
  mkdir -p "$dir"
  hold=$(maneuver_value "$file" hold_pitch)
  local tilt
  tilt=$(maneuver_value "$file" fall_tilt)
  duration=$(awk -v s="$(maneuver_length "$file")" 'BEGIN { print s + 1 }')
  local states
  states=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.02 + 0.5 }')
  SPLITMPC_BUILD=$build scripts/netns-run bash scripts/lib/demo-inside.sh "$dir" quadruped "" --run-id "$id" \
    --mode centralized --maneuver "$name" --joint-csv "$dir/joints.csv" -- --duration "$duration" --clock lockstep --no-push \
    --fall-tilt "$tilt" --hold-pitch "$hold" > "$dir/out.txt" 2>&1 || { cat "$dir/out.txt"; fail "$name: launcher failed"; }
  cat "$dir/out.txt"
  check_run "$name" "$dir" "$id" "$states"
  value() { grep -oE "^  \"$1\": [^,]*" "$dir/simulator.json" | sed -E 's/^  "[^"]+": //'; }
  [ "$(value fell)" = false ] || fail "$name: fell ($(value fall_cause))"
  pitch=$(value max_pitch_up_rad) held=$(value pitch_hold_s)
  awk -v p="$pitch" -v h="$hold" 'BEGIN { exit !(p >= h) }' || fail "$name: largest nose-up pitch $pitch rad (expected >= $hold)"
  awk -v s="$held" 'BEGIN { exit !(s >= 3) }' || fail "$name: pitch_hold_s $held (expected >= 3 s)"
  echo "$name: nose-up pitch up to $pitch rad, at least $hold rad for $held s, no fall"
  # The coordinator's summary names the maneuver, not the gait it replaced.
  grep -q "^  \"maneuver\": \"$name\"," "$dir/coordinator.json" && grep -q '^  "gait": null,' "$dir/coordinator.json" \
    || fail "$name: coordinator.json does not name the maneuver (or still names a gait): $(grep -E '"(maneuver|gait)"' "$dir/coordinator.json" | tr -d '\n')"
}

# The measured state at time T (s; the last row if T < 0) of DIR/joints.csv: nose-up pitch, roll
# (rad), base x and z (m).
state_at() {  # DIR T
  awk -F, -v t="$2" 'NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    { w = $col["base_qw"]; x = $col["base_qx"]; y = $col["base_qy"]; z = $col["base_qz"]
      s = 2 * (w * y - z * x); if (s > 1) s = 1; if (s < -1) s = -1
      row = sprintf("%.4f %.4f %.4f %.4f", -atan2(s, sqrt(1 - s * s)), atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                    $col["base_x"], $col["base_z"])
      if (t >= 0 && $col["sim_time_s"] >= t - 1e-9) { print row; found = 1; exit } }
    END { if (!found) print row }' "$1/joints.csv"
}

run_maneuver stand_up
# The walk begins with the first phase that has a velocity: the sum of the durations before it.
walk_from=$(awk '/\{name:/ { if ($0 ~ /velocity: *[0-9.]*[1-9]/) { print t; found = 1; exit }
                             match($0, /duration: *[0-9.]+/); t += substr($0, RSTART + 9, RLENGTH - 9) + 0 }
                 END { if (!found) print -1 }' config/maneuvers/stand_up.yaml)
awk -v t="$walk_from" 'BEGIN { exit !(t > 0) }' || fail "stand_up: no phase with a velocity in config/maneuvers/stand_up.yaml"
read -r _ _ x0 _ <<< "$(state_at "$logs/stand_up" "$walk_from")"
read -r end_pitch _ x1 _ <<< "$(state_at "$logs/stand_up" -1)"
awk -v a="$x0" -v b="$x1" 'BEGIN { exit !(b - a >= 0.5) }' \
  || fail "stand_up: the base moved $(awk -v a="$x0" -v b="$x1" 'BEGIN { print b - a }') m from the walk's start at $walk_from s (expected >= 0.5 m)"
awk -v p="$end_pitch" -v h="$hold" 'BEGIN { exit !(p >= h) }' || fail "stand_up: ends at $end_pitch rad nose-up (expected >= $hold)"
echo "stand_up: walked from x = $x0 m at $walk_from s to $x1 m, ending at $end_pitch rad nose-up"

run_maneuver stand_up_and_down
read -r end_pitch end_roll _ end_height <<< "$(state_at "$logs/stand_up_and_down" -1)"
awk -v p="$end_pitch" -v r="$end_roll" -v h="$end_height" 'BEGIN { exit !(p < 0.1 && p > -0.1 && r < 0.1 && r > -0.1 && h >= 0.3) }' \
  || fail "stand_up_and_down: the run does not end standing (pitch $end_pitch, roll $end_roll rad, base height $end_height m)"
echo "stand_up_and_down: ends standing (nose-up pitch $end_pitch, roll $end_roll rad, base $end_height m)"
