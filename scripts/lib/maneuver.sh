# A maneuver file's numbers for the shell (scripts/demo, test/scenario/stand_up.sh); sourced. The
# file has its top-level numbers at the start of a line and one phase per line with its duration
# (gait/maneuver.hpp, config/maneuvers/*.yaml).
#   maneuver_value FILE KEY   the top-level number KEY (fall_tilt, hold_pitch)
#   maneuver_length FILE      s, the sum of the phases' durations
maneuver_value() { grep -oE "^$2: *[0-9.]+" "$1" | sed -E 's/^[a-z_]+: *//'; }
maneuver_length() { grep -oE "duration: *[0-9.]+" "$1" | sed -E 's/duration: *//' | awk '{s += $1} END {print s}'; }
