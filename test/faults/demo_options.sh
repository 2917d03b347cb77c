#!/usr/bin/env bash
# Faults: scripts/demo's command line. `--help` lists every option the README documents for the
# demo and exits 0; a bad option or value stops the demo with exit code 2 and a message naming the
# option, before anything is installed, built or started (no segment, no process).
#   demo_options.sh SOURCE_DIR
set -uo pipefail
src=$1
cd "$src"
fail() { echo "FAILED: $*"; exit 1; }

help=$(scripts/demo --help) || fail "--help: exit code $? (expected 0)"
# The options of README.md's "Running it" section for scripts/demo.
for option in --robot --mode --partition --gait --velocity --duration --seed --no-push --realtime \
              --viewer --record --teleop --spy --log --summary --maneuver; do
  grep -qE -- "^#? *${option}( |$)" <<< "$help" || fail "--help does not describe $option"
done
echo "demo --help: 16 options described"

# CASE EXPECTED-TEXT ARGS...: exit code 2 and the text on stderr, nothing started.
refused() {
  local expect=$1
  shift
  local before
  before=$(ls /dev/shm 2>/dev/null | grep -c '^splitmpc_' || true)
  local err
  err=$(DISPLAY= scripts/demo "$@" 2>&1 >/dev/null)
  local rc=$?
  [ $rc = 2 ] || fail "scripts/demo $*: exit code $rc (expected 2): $err"
  grep -qF -- "$expect" <<< "$err" || fail "scripts/demo $*: no '$expect' in: $err"
  [ "$(ls /dev/shm 2>/dev/null | grep -c '^splitmpc_' || true)" = "$before" ] || fail "scripts/demo $*: a segment appeared"
  echo "refused: scripts/demo $*: $err"
}
refused "unknown option '--bogus'" --bogus
refused "--robot: no config/robots/nosuchrobot.yaml" --robot nosuchrobot
refused "--mode: 'fast'" --mode fast
refused "--gait: 'gallop'" --gait gallop
refused "--duration: '-1'" --duration -1
refused "--seed: 'x'" --seed x
refused "--velocity: 'fast'" --velocity fast
refused "--partition: no config/partitions/nosuch.yaml" --partition nosuch
refused "run.avi' (expected a file name ending in .mp4)" --record run.avi
refused "--viewer: no DISPLAY" --viewer
refused "--maneuver: no config/maneuvers/nosuch.yaml" --maneuver nosuch
refused "--maneuver: needs --mode distributed or centralized" --maneuver stand_up --mode stand
echo "demo options: passed"
