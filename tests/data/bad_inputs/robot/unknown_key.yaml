name: icub
model: ../../../../models/icub/icub.xml
frames:
  left_foot: l_sole
  right_foot: r_sole
  waist: waist
  head: head_centre
  left_hand: l_palm
  right_hand: r_palm
groups:
  hips: [l_hip_pitch, l_hip_roll, l_hip_yaw, r_hip_pitch, r_hip_roll, r_hip_yaw]
  torso: [torso_pitch, torso_roll, torso_yaw]
  shoulders: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw,
              r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw]
  knees: [l_knee, r_knee]
  ankles: [l_ankle_pitch, l_ankle_roll, r_ankle_pitch, r_ankle_roll]
  elbows: [l_elbow, r_elbow]
  wrists: [l_wrist_prosup, r_wrist_prosup]
  neck: [neck_pitch, neck_roll, neck_yaw]
limits:
  l_hip_pitch:      {torque: 55.5, velocity: 5.1}
  l_hip_roll:       {torque: 37.0, velocity: 7.6}
  l_hip_yaw:        {torque: 37.0, velocity: 7.6}
  l_knee:           {torque: 37.0, velocity: 7.6}
  l_ankle_pitch:    {torque: 37.0, velocity: 7.6}
  l_ankle_roll:     {torque: 37.0, velocity: 7.6}
  r_hip_pitch:      {torque: 55.5, velocity: 5.1}
  r_hip_roll:       {torque: 37.0, velocity: 7.6}
  r_hip_yaw:        {torque: 37.0, velocity: 7.6}
  r_knee:           {torque: 37.0, velocity: 7.6}
  r_ankle_pitch:    {torque: 37.0, velocity: 7.6}
  r_ankle_roll:     {torque: 37.0, velocity: 7.6}
  torso_pitch:      {torque: 55.5, velocity: 5.1}
  torso_roll:       {torque: 37.0, velocity: 5.1}
  torso_yaw:        {torque: 37.0, velocity: 5.1}
  neck_pitch:       {torque: 8.0, velocity: 7.0}
  neck_roll:        {torque: 8.0, velocity: 7.0}
  neck_yaw:         {torque: 8.0, velocity: 7.0}
  l_shoulder_pitch: {torque: 25.0, velocity: 7.0}
  l_shoulder_roll:  {torque: 25.0, velocity: 7.0}
  l_shoulder_yaw:   {torque: 25.0, velocity: 7.0}
  l_elbow:          {torque: 15.0, velocity: 7.0}
  l_wrist_prosup:   {torque: 3.0, velocity: 7.0}
  r_shoulder_pitch: {torque: 25.0, velocity: 7.0}
  r_shoulder_roll:  {torque: 25.0, velocity: 7.0}
  r_shoulder_yaw:   {torque: 25.0, velocity: 7.0}
  r_elbow:          {torque: 15.0, velocity: 7.0}
  r_wrist_prosup:   {torque: 3.0, velocity: 7.0}
home:
  l_hip_pitch: 0.35
  l_knee: -0.70
  l_ankle_pitch: 0.35
  r_hip_pitch: 0.35
  r_knee: -0.70
  r_ankle_pitch: 0.35
  l_shoulder_pitch: 0.10
  l_shoulder_roll: 0.10
  l_elbow: 0.90
  r_shoulder_pitch: 0.10
  r_shoulder_roll: 0.10
  r_elbow: 0.90
chains:
  leg: [l_hip_1, l_lower_leg, l_ankle_1, l_sole]
  arm: [l_shoulder_1, l_forearm, l_hand, l_palm]
  trunk: [waist, shoulder_centre]
colour: red
