#!/usr/bin/env bash
# Scenario: the shipped maneuver stand_up (config/maneuvers/stand_up.yaml) through the demo's
# process set (simulator, coordinator, centralized solver process; lockstep, no pushes): the
# quadruped rears onto its hind feet, holds the upright pose stepping in place, and comes back
# down onto four feet. The run is the maneuver and 1 s, as scripts/demo --maneuver runs it
# (9.28 s). Fails on a fall (the file's fall_tilt, or the trunk on the floor), unless the trunk
# stays at least the file's hold_pitch (1.2 rad) nose-up for 3 s in one stretch, unless the run
# ends standing (the last measured state: |pitch| and |roll| within 0.1 rad, the base at least
# 0.3 m up; nominal 0.38 m), or if a state is not answered once.
#   stand_up.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
cd "$src"
fail() { echo "FAILED: $*"; exit 1; }
# shellcheck source=scenario_lib.sh
source "$src/test/scenario/scenario_lib.sh"

file=config/maneuvers/stand_up.yaml
key() { grep -oE "^$1: *[0-9.]+" "$file" | sed -E 's/^[a-z_]+: *//'; }
hold=$(key hold_pitch) tilt=$(key fall_tilt)
# One phase per line with its duration (gait/maneuver.hpp), as scripts/demo reads it.
duration=$(grep -oE "duration: *[0-9.]+" "$file" | sed -E 's/duration: *//' | awk '{s += $1} END {print s + 1}')
states=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.02 + 0.5 }')
id=scenario_stand_up_$$
SPLITMPC_BUILD=$build scripts/netns-run bash scripts/lib/demo-inside.sh "$logs" quadruped "" --run-id "$id" \
  --mode centralized --maneuver stand_up --joint-csv "$logs/joints.csv" -- --duration "$duration" --clock lockstep --no-push \
  --fall-tilt "$tilt" --hold-pitch "$hold" > "$logs/out.txt" 2>&1 || { cat "$logs/out.txt"; fail "launcher failed"; }
cat "$logs/out.txt"
check_run stand_up "$logs" "$id" "$states"
value() { grep -oE "^  \"$1\": [^,]*" "$logs/simulator.json" | sed -E 's/^  "[^"]+": //'; }
[ "$(value fell)" = false ] || fail "stand_up: fell ($(value fall_cause))"
pitch=$(value max_pitch_up_rad) held=$(value pitch_hold_s)
awk -v p="$pitch" -v h="$hold" 'BEGIN { exit !(p >= h) }' || fail "stand_up: largest nose-up pitch $pitch rad (expected >= $hold)"
awk -v s="$held" 'BEGIN { exit !(s >= 3) }' || fail "stand_up: pitch_hold_s $held (expected >= 3 s)"
# The last row of the measured states: roll and pitch of the base quaternion, the base height.
last=$(awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
  { w = $col["base_qw"]; x = $col["base_qx"]; y = $col["base_qy"]; z = $col["base_qz"]; h = $col["base_z"] }
  END { s = 2 * (w * y - z * x); if (s > 1) s = 1; if (s < -1) s = -1
        printf "%.4f %.4f %.4f", atan2(s, sqrt(1 - s * s)), atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)), h }' "$logs/joints.csv")
read -r end_pitch end_roll end_height <<< "$last"
awk -v p="$end_pitch" -v r="$end_roll" -v h="$end_height" 'BEGIN { exit !(p < 0.1 && p > -0.1 && r < 0.1 && r > -0.1 && h >= 0.3) }' \
  || fail "stand_up: the run does not end standing (pitch $end_pitch, roll $end_roll rad, base height $end_height m)"
echo "stand_up: nose-up pitch up to $pitch rad, at least $hold rad for $held s, no fall; ends standing (pitch $end_pitch, roll $end_roll rad, base $end_height m)"
