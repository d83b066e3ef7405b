# Bad URDF robot for tests/robot/urdf_test.cc: l_knee has no torque limit.


name: urdf_biped
model: urdf_biped/robot.urdf
frames:
  left_foot: l_sole
  right_foot: r_sole
  waist: base
  head: head
  left_hand: l_palm
  right_hand: r_palm
groups:
  hips: [l_hip_pitch, r_hip_pitch]
  knees: [l_knee, r_knee]
  ankles: [l_ankle_pitch, r_ankle_pitch]
  torso: [torso_pitch]
  shoulders: [l_shoulder_pitch, r_shoulder_pitch]
  elbows: [l_elbow, r_elbow]
limits:
  torso_pitch:      {torque: 40, velocity: 5, kp: 400, kv: 8}
  l_hip_pitch:      {torque: 40, velocity: 5, kp: 400, kv: 8}
  l_knee:           {velocity: 5, kp: 400, kv: 8}
  l_ankle_pitch:    {torque: 40, velocity: 5, kp: 400, kv: 8}
  r_hip_pitch:      {torque: 40, velocity: 5, kp: 400, kv: 8}
  r_knee:           {torque: 40, velocity: 5, kp: 400, kv: 8}
  r_ankle_pitch:    {torque: 40, velocity: 5, kp: 400, kv: 8}
  l_shoulder_pitch: {torque: 10, velocity: 5}
  l_elbow:          {torque: 10, velocity: 5}
  r_shoulder_pitch: {torque: 10, velocity: 5}
  r_elbow:          {torque: 10, velocity: 5}
home:
  l_hip_pitch: 0.1
  l_knee: -0.2
  l_ankle_pitch: 0.1
  r_hip_pitch: 0.1
  r_knee: -0.2
  r_ankle_pitch: 0.1
  l_elbow: 0.3
  r_elbow: 0.3
chains:
  leg: [l_thigh, l_shank, l_foot, l_sole]
  arm: [l_upper_arm, l_forearm, l_palm]
