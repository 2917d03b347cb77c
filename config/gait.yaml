# Gait and references of the MPC (gait/gait.hpp). Every key optional; unknown keys refused.
# The coordinator's command line (--gait, --velocity, --yaw-rate, --ee-task) overrides these, and
# lcmt_user_command messages on USER_COMMAND change the command while it runs.
gait: trot                # trot | pace | crawl | stand (phase patterns by contact name LF RF LH RH)
duty_factor: 0.65         # stance share of a period of the trot and the pace, in (0, 1)
crawl_duty_factor: 0.8    # the crawl's, in (0.75, 1): three feet always on the ground
step_frequency_froude: 0.2664 # step frequency x sqrt(h / |g|), h the robot's nominal base height, in (0, 2]
                          # (dynamic similarity: 1.35 Hz for the quadruped, 1.71 Hz for solo12, 1.11 Hz for anymal_c)
step_height_ratio: 0.2618 # swing-foot apex above its stance height / h, in [0, 1] (0.1 m for the quadruped,
                          # 0.063 m for solo12)
velocity: [0.0, 0.0]      # forward, lateral in the heading frame, m/s, each within max_velocity
yaw_rate: 0.0             # rad/s, within max_yaw_rate
base_height: 0.0          # m above the ground, within base_height_limits; 0 keeps the robot's nominal height
# Limits of every command (this file's, the coordinator's command line, lcmt_user_command on
# USER_COMMAND): the coordinator refuses a command outside them, and the keyboard controller
# (scripts/teleop) steps within them.
max_velocity: [2.0, 2.0]  # m/s, largest |forward|, |lateral|, each >= 0
max_yaw_rate: 3.0         # rad/s, largest |yaw rate|, >= 0
base_height_limits: [0.0, 1.0]  # m, [min, max] of a base_height other than 0, 0 <= min <= max
ee_task: none             # none | spiral: the end-effector follows a triangular spiral in the world
spiral_radius: 0.08       # m, corners of the spiral's triangle from its centre, in [0, 0.5]
spiral_period: 2.0        # s per lap of the triangle, in (0.1, 100]
