# wbmo robot description of the iCub-sized humanoid (models/icub/README.md gives the
# source of every number). Angles in rad, torques in N m, velocities in rad/s.
name: icub
model: icub.xml

# role -> MuJoCo site
frames:
  left_foot: l_sole      # centre of the left sole, on the sole surface
  right_foot: r_sole
  waist: waist           # origin of the root link (the floating base)
  head: head_centre      # head centre
  left_hand: l_palm      # palm centre
  right_hand: r_palm

# Joint groups of the cost weights (paper Eq. 13: v = 5 hips, torso, shoulders;
# 0.1 knees, ankles; 1 otherwise).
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

# Per joint: torque limit (must equal the MJCF actuator forcerange when the MJCF has one)
# and velocity limit. Legs: published (hip pitch 55.5 N m / 5.1 rad/s, other leg joints
# 37 N m / 7.6 rad/s); torso, neck and arms: our choices (README.md).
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

# THE EARLIER HOME POSTURE (knee -0.2 rad), for the ablation of issue #11 only
# (configs/ablation/today.yaml, home_knee_0.2.yaml); otherwise identical to robot.yaml.
# Home posture (rad): standing with slightly bent knees (feet flat: hip + knee + ankle
# pitch = 0), upper arms near vertical, forearms forward (hands at Z ~0.49 m). Joints not listed are 0. The floating base
# is placed by the loader (soles on the floor, sole-centre midpoint at the origin).
home:
  l_hip_pitch: 0.10
  l_knee: -0.20
  l_ankle_pitch: 0.10
  r_hip_pitch: 0.10
  r_knee: -0.20
  r_ankle_pitch: 0.10
  l_shoulder_pitch: 0.10
  l_shoulder_roll: 0.10
  l_elbow: 0.90
  r_shoulder_pitch: 0.10
  r_shoulder_roll: 0.10
  r_elbow: 0.90

# Limb chains for retargeting (paper Eq. 10: k = robot limb length / human limb length).
# Points are site or body names in order (body origin = joint centre; a site wins over a
# body of the same name); the length is the sum of the distances between consecutive
# points at home.
chains:
  leg: [l_hip_1, l_lower_leg, l_ankle_1, l_sole]           # hip -> knee -> ankle -> sole
  arm: [l_shoulder_1, l_forearm, l_hand, l_palm]           # shoulder -> elbow -> wrist -> palm
  trunk: [waist, shoulder_centre]                           # root -> shoulder level
