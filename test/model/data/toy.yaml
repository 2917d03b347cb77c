# Test robot for the model tests (see toy.urdf).
name: toy
urdf: toy.urdf
base_link: trunk
joints: [L_hip, L_knee, arm_yaw, R_hip, R_knee]
contacts:
  - {name: L, frame: L_foot, radius: 0.02}
  - {name: R, frame: R_foot, radius: 0.02}
end_effectors: [{name: ee, frame: arm_ee}]
limits: {arm_yaw: {effort: 12.0}}
nominal:
  base_height: 0.35
  posture: {L_hip: 0.3, L_knee: -0.8, arm_yaw: 0.0, R_hip: 0.3, R_knee: -0.8}
