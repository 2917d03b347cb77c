# Maneuver stand_up (the paper's Fig. 1, top): from standing, the quadruped rears onto its hind
# feet, holds the upright pose stepping in place on them, walks forward on them and stops, still
# upright. Schema: gait/maneuver.hpp.
# Each phase gives the contacts on the ground during it (stance, or stepping in turn) and the pose
# reached at its end (trunk pitch, nose-up positive, and the joints that differ from the nominal
# posture); the pose moves from one phase's end to the next along a smoothstep. The base is placed
# so that the pivot feet stay where they stood; while they step, the reference follows the
# measured base. After the last phase its pose holds, stepping in place.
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
  # Walking: the speed rises to 0.2 m/s over 4 periods (the paper's walk), holds for 6, falls to 0
  # over 4; the hind hips a little more flexed than in the hold put the centre of mass ahead.
  - {name: walk, duration: 2.96, stance: [], pitch: 1.25, velocity: 0.2,
     posture: &walking {LF_HFE: 2.0, LF_KFE: -2.4, RF_HFE: 2.0, RF_KFE: -2.4, LH_HFE: 1.95, LH_KFE: -1.56, RH_HFE: 1.95, RH_KFE: -1.56},
     stepping: {contacts: [LH, RH], period: 0.74, duty: 0.65, height: 0.05}}
  - {name: walk_on, duration: 4.44, stance: [], pitch: 1.25, velocity: 0.2, posture: *walking,
     stepping: {contacts: [LH, RH], period: 0.74, duty: 0.65, height: 0.05}}
  - {name: stop, duration: 2.96, stance: [], pitch: 1.25, velocity: 0.0, posture: *walking,
     stepping: {contacts: [LH, RH], period: 0.74, duty: 0.65, height: 0.05}}
