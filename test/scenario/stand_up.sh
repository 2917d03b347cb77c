#!/usr/bin/env bash
# Scenario: the shipped maneuver stand_up (config/maneuvers/stand_up.yaml) through the demo's
# process set (simulator, coordinator, centralized solver process; lockstep, no pushes): the
# quadruped rears onto its hind feet and holds the upright pose, stepping in place. The run is
# the maneuver, 5 s (settle, push and rear 1.3 s, the hold 3.7 s). Fails on a fall (the file's
# fall_tilt, or the trunk on the floor), unless the trunk stays at least the file's hold_pitch
# (1.2 rad) nose-up for 3 s in one stretch, or if a state is not answered once.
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
id=scenario_stand_up_$$
SPLITMPC_BUILD=$build scripts/netns-run bash scripts/lib/demo-inside.sh "$logs" quadruped "" --run-id "$id" \
  --mode centralized --maneuver stand_up -- --duration 5.0 --clock lockstep --no-push \
  --fall-tilt "$tilt" --hold-pitch "$hold" > "$logs/out.txt" 2>&1 || { cat "$logs/out.txt"; fail "launcher failed"; }
cat "$logs/out.txt"
check_run stand_up "$logs" "$id" 250
value() { grep -oE "^  \"$1\": [^,]*" "$logs/simulator.json" | sed -E 's/^  "[^"]+": //'; }
[ "$(value fell)" = false ] || fail "stand_up: fell ($(value fall_cause))"
pitch=$(value max_pitch_up_rad) held=$(value pitch_hold_s)
awk -v p="$pitch" -v h="$hold" 'BEGIN { exit !(p >= h) }' || fail "stand_up: largest nose-up pitch $pitch rad (expected >= $hold)"
awk -v s="$held" 'BEGIN { exit !(s >= 3) }' || fail "stand_up: pitch_hold_s $held (expected >= 3 s)"
echo "stand_up: nose-up pitch up to $pitch rad, at least $hold rad for $held s, no fall"
