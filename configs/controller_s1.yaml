# Whole-body controller with the paper's stack S1 (Gomes et al. 2019, Eq. 4) for the
# iCub-sized model (models/icub): the controller of the lift-box experiment
# (configs/lift_box.yaml refers to this file). Loaded by control::LoadControllerConfig; the
# same keys may instead be embedded as the `controller:` mapping of an experiment config.
# Units: m, rad, s. Frames are robot.yaml roles; every Cartesian axis is in the world frame.
# Task axes as in the paper: Waist Z follows waist_z, its X, Y and orientation are free; CoM X
# follows com_x, Y is held; hands X and Z follow the hand ProMP, Y is held; feet: full pose
# held; Head: the neck joints held. Every held axis keeps its value at t = 0.

control_period: 0.005   # s: 200 Hz (paper's robot: 100 Hz-1 kHz); see src/wbmo/sim/rollout.h
# Gains in 1/s (gain * control_period <= 1; the feet use 1/T, deadbeat); error saturation
# max_error 5 cm on the driven tasks. Damped least squares eps I per level (Eq. 1's
# regularization). Level 2 (hands, CoM) takes the smallest
# eps of {1e-8, 1e-4, 3e-4, 1e-3} without a tick-to-tick limit cycle: at the bottom of the
# squat the hands cannot reach their references and, with eps_2 <= 1e-4, torso roll, shoulder
# roll and ankle roll alternate between two configurations every control tick (torso roll
# +-0.7 deg; mean |second difference| of the joint targets over the roll-out of `all`: 1.53
# mrad/tick with 1e-4, 0.20 with 3e-4). Level 1 keeps 1e-4 (10 s standing: 2 mm base drift,
# tests/sim/rollout_test.cc).
regularization: [1.0e-4, 3.0e-4]

tasks:
  LeftFoot:  {type: frame, frame: left_foot, axes: [position, orientation], gain: 200}
  RightFoot: {type: frame, frame: right_foot, axes: [position, orientation], gain: 200}
  Head:      {type: joints, group: neck, gain: 10}
  # Waist: Z only, as the paper names it (Section IV-A, "Z-Axis of the waist"): the pelvis
  # pitches freely, as the recorded people's pelvis does (data/demos/README.md); level 1
  # stays well posed (NOTES.md: yaw and roll stay within 0.01 deg over the roll-outs).
  Waist:     {type: frame, frame: waist, axes: [z], gain: 20, max_error: 0.05}
  LeftHand:  {type: frame, frame: left_hand, axes: [position], gain: 20, max_error: 0.05}
  RightHand: {type: frame, frame: right_hand, axes: [position], gain: 20, max_error: 0.05}
  CoM:       {type: com, axes: [x, y], gain: 20, max_error: 0.05}

stack: "(LeftFoot + RightFoot + Head + Waist) / (LeftHand + RightHand + CoM)"

limits:
  joint_position: {enabled: true, margin: 0.0}   # Eq. 3
  joint_velocity: {enabled: true, scale: 1.0}    # Eq. 2
  com_support: {enabled: false}                  # not in the paper's controller
