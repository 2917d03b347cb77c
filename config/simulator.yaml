# splitmpc_simulator settings. Every key is optional (defaults in simulator/simulator_config.hpp);
# unknown keys are refused.
physics_rate: 1000          # Hz, MuJoCo steps per simulated second
control_period: 0.02        # s, MPC period (50 Hz): lockstep simulates one period per command
state_publish_rate: 500     # Hz, realtime clock only (lockstep publishes one state per period)
clock: lockstep             # lockstep | realtime
lockstep_timeout: 5.0       # s of wall time to wait for the command answering a state
duration: 0                 # s of simulated time; 0 = until Ctrl-C
seed: 1                     # seeds the pushes (std::mt19937_64)
lcm_url: "udpm://239.255.76.67:7667?ttl=0"   # only inside a private network namespace
channels: {state: ROBOT_STATE, command: JOINT_COMMAND}
torque_clipping: true       # clip tau to the joint effort limits
trunk_contact: true         # the trunk's collision box touches the floor too (feet always do)
fall_tilt: 0.5              # rad: a |roll| or |pitch| beyond it counts as a fall (a maneuver's file gives its own)
hold_pitch: 0.0             # rad, > 0: the summary's pitch_hold_s is the longest time the trunk stayed at
                            # least this much nose-up (a maneuver's file gives it); 0: not counted
push:                       # disturbances on the base, as in the paper
  enabled: true
  max_force_per_mass: 1.47  # N/kg, magnitude uniform in [0, max_force_per_mass x robot mass] (30 N for the 20.4 kg quadruped),
                            # unless the robot YAML's tuning.push_max_force gives the bound in N
  duration: 0.1             # s
  interval: 2.0             # s between push starts
  start: 1.0                # s, time of the first push
  direction: horizontal     # horizontal | 3d
gravity_z: -9.81            # m/s^2
friction: 0.9               # foot-floor sliding friction
joint_damping: 0.0          # Nm s/rad
joint_armature: 0.0         # kg m^2
