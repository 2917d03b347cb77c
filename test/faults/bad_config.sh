#!/usr/bin/env bash
# Faults: a malformed config stops start-up with exit code 2 and an error naming the file, the key,
# the value and what is expected; nothing is started (no solver process, no segment). The
# simulator (exit code 1 on any error) names the options a refused value may have come from.
#   bad_config.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src=$1 build=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
coordinator=$build/coordinator/splitmpc_coordinator
fail() { echo "FAILED: $*"; exit 1; }

# CASE NAME EXPECTED-TEXT ARGS...: exit code 2, the text in stderr, no segment, no child left.
check() {
  local name=$1 expect=$2
  shift 2
  local id=faults_cfg_${name}_$$
  "$coordinator" --mode distributed --nodes 10 --run-id "$id" --lcm-url memq:// --duration 1 "$@" \
    > "$tmp/$name.out" 2> "$tmp/$name.err"
  local rc=$?
  [ $rc = 2 ] || { cat "$tmp/$name.err"; fail "$name: exit code $rc (expected 2)"; }
  grep -qF -- "$expect" "$tmp/$name.err" || { cat "$tmp/$name.err"; fail "$name: no '$expect' in the error"; }
  [ ! -e "/dev/shm/splitmpc_$id" ] || fail "$name: a segment was created"
  ! grep -q "solver " "$tmp/$name.out" || fail "$name: solver processes were started"
  echo "$name: refused: $(head -n 1 "$tmp/$name.err")"
}

printf 'horizon:\n  nodes: 50\n  dt: -0.01\n' > "$tmp/ocp_dt.yaml"
check ocp_value "horizon.dt" --ocp "$tmp/ocp_dt.yaml"
printf 'rho: 200\nrhoo: 1\n' > "$tmp/admm_key.yaml"
check admm_key "$tmp/admm_key.yaml: rhoo" --admm "$tmp/admm_key.yaml"
printf 'rho: [1, 2\n' > "$tmp/admm_yaml.yaml"
check admm_syntax "$tmp/admm_yaml.yaml: line" --admm "$tmp/admm_yaml.yaml"
printf 'robot: quadruped\nsubsystems:\n  - {name: front, joints: [LF_HAA], contacts: [LF]}\n' > "$tmp/partition_gap.yaml"
check partition_gap "$tmp/partition_gap.yaml" --partition "$tmp/partition_gap.yaml"
printf 'gait: trot\nduty_factor: 1.5\n' > "$tmp/gait.yaml"
check gait_value "$tmp/gait.yaml: duty_factor: 1.5" --gait-config "$tmp/gait.yaml"
check cores "--cores: '0,7'" --cores 0,7
check admm_iterations_fraction "--admm-iterations: '2.5' (expected an integer in [1, 20])" --admm-iterations 2.5
check admm_iterations_zero "--admm-iterations: '0' (expected a number in [1" --admm-iterations 0
check robot "nosuchrobot" --robot nosuchrobot
# A robot YAML pointing to a URDF whose trunk mass is negative (the URDF loader's check).
sed 's|<mass value="9"/>|<mass value="-9"/>|' "$src/config/robots/quadruped.urdf" > "$tmp/bad_mass.urdf"
sed 's|^urdf: .*|urdf: bad_mass.urdf|' "$src/config/robots/quadruped.yaml" > "$tmp/bad_mass.yaml"
check urdf_mass "$tmp/bad_mass.urdf" --robot "$tmp/bad_mass.yaml" --mode centralized
# The simulator: a value from its command line that the config would refuse is named with the
# command line's options (exit code 1, before LCM is opened).
simulator=$build/simulator/splitmpc_simulator
"$simulator" --lcm-url memq:// --duration 0.1 --fall-tilt 0.3 --hold-pitch 0.4 > "$tmp/sim.out" 2> "$tmp/sim.err"
rc=$?
[ $rc = 1 ] || { cat "$tmp/sim.err"; fail "simulator_cli: exit code $rc (expected 1)"; }
grep -qF "config/simulator.yaml with the command line's --duration, --lcm-url, --fall-tilt, --hold-pitch: hold_pitch: 0.4 (expected rad in [0, fall_tilt 0.3))" "$tmp/sim.err" \
  || { cat "$tmp/sim.err"; fail "simulator_cli: the error does not name the command line's options"; }
echo "simulator_cli: refused: $(head -n 1 "$tmp/sim.err")"
echo "bad configs: passed"
