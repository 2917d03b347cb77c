# Maneuver stand_up_and_down: stand_up's rearing and hold (config/maneuvers/stand_up.yaml), then
# back down onto four feet instead of the walk. Schema: gait/maneuver.hpp.
# Each phase gives the contacts on the ground during it (stance, or stepping in turn) and the pose
# reached at its end (trunk pitch, nose-up positive, and the joints that differ from the nominal
# posture); the pose moves from one phase's end to the next along a smoothstep. The base is placed
# so that the pivot feet stay where they stood; while they step, the reference follows the
# measured base. After the last phase its pose holds.
pivot: [LH, RH]
fall_tilt: 1.8        # rad, the simulator's fall bound for this maneuver (scripts/demo passes it)
hold_pitch: 1.2       # rad nose-up: the simulator's pitch_hold_s counts the time at least this far up
phases:
  - {name: settle, duration: 0.3, stance: [LF, RF, LH, RH]}
  # On four feet: the front legs push the trunk up, the hind legs crouch.
  - {name: push, duration: 0.4, stance: [LF, RF, LH, RH], pitch: 0.35,
     posture: {LF_HFE: 0.6, LF_KFE: -1.0, RF_HFE: 0.6, RF_KFE: -1.0, LH_HFE: 1.2, LH_KFE: -1.9, RH_HFE: 1.2, RH_KFE: -1.9}}
  # Onto the hind feet, front legs folded; at 1.25 rad this posture has the centre of mass over
  # the hind feet.
  - {name: rear, duration: 0.6, stance: [LH, RH], pitch: 1.25,
     posture: &upright {LF_HFE: 2.0, LF_KFE: -2.4, RF_HFE: 2.0, RF_KFE: -2.4, LH_HFE: 1.86, LH_KFE: -1.56, RH_HFE: 1.86, RH_KFE: -1.56}}
  # Upright, stepping in place (the trot's 1.35 Hz): the steps keep the balance two point feet
  # cannot keep standing still. 7 periods; it ends with both hind feet down.
  - {name: hold, duration: 5.18, stance: [], pitch: 1.25, posture: *upright,
     stepping: {contacts: [LH, RH], period: 0.74, duty: 0.65, height: 0.05}}
  # Down onto the front feet, front knees stretched to reach the floor; then the nominal stand.
  - {name: lower, duration: 0.8, stance: [LH, RH], posture: {LF_KFE: -1.0, RF_KFE: -1.0}}
  - {name: stand, duration: 1.0, stance: [LF, RF, LH, RH]}
