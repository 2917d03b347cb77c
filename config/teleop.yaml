# The keyboard controller (scripts/teleop, teleop/command.hpp). Every key optional; unknown keys
# refused. Its limits are the coordinator's: config/gait.yaml's max_velocity, max_yaw_rate and
# base_height_limits (or the file given to both with --gait-config).
velocity_step: 0.1     # m/s per press of w/s (forward) and a/d (lateral), > 0
yaw_rate_step: 0.1     # rad/s per press of j/l, > 0
height_step: 0.02      # m per press of r/f, > 0
ee_step: 0.02          # m per press of i/k, u/o, y/h (end-effector target), > 0
ee_reach: 0.15         # m, largest move of the target from its nominal place per axis, >= 0
publish_rate: 10.0     # Hz, the command is repeated this often and sent on every change, > 0
refresh_rate: 10.0     # Hz, screen redraws, > 0
