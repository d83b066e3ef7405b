robot: ../../../../models/icub
demonstrations:
  manifest: ../../../../data/demos/manifest.yaml
  retargeting:
    samples: 100
    chains: {waist: [leg], com: [leg], hands: [arm, trunk]}
    hands_relative_to: pelvis
promp:
  n_basis: 5
  width: 0
  ridge: 1.0e-6
  prior_variance: 1.0e-4
trajectories:
  waist_z: [Waist.z]
  com_x: [CoM.x]
  rhand_x: [LeftHand.x, RightHand.x]
  rhand_z: [LeftHand.z, RightHand.z]
variables:
  - {trajectory: waist_z, lower: 0.0, upper: 1.0}
  - {trajectory: com_x, lower: -0.5, upper: 0.5}
sets:
  single_demos: true
  combined:
    r_all: [straight]
    s_all: [bent]
    all: [straight, bent]
controller:
  control_period: 0.005
  regularization: [1.0e-4, 3.0e-4]
  tasks:
    LeftFoot:  {type: frame, frame: left_foot, axes: [position, orientation], gain: 200}
    RightFoot: {type: frame, frame: right_foot, axes: [position, orientation], gain: 200}
    Head:      {type: joints, group: neck, gain: 10}
    Waist:     {type: frame, frame: waist, axes: [z], gain: 20, max_error: 0.05}
    LeftHand:  {type: frame, frame: left_hand, axes: [position], gain: 20, max_error: 0.05}
    RightHand: {type: frame, frame: right_hand, axes: [position], gain: 20, max_error: 0.05}
    CoM:       {type: com, axes: [x, y], gain: 20, max_error: 0.05}
  stack: "(LeftFoot + RightFoot + Head + Waist) / (LeftHand + RightHand + CoM)"
  limits:
    joint_position: {enabled: true, margin: 0.0}
    joint_velocity: {enabled: true, scale: 1.0}
    com_support: {enabled: false}
rollout:
  physics_dt: 0.001
  settle_time: 0.3
  duration: 4.0
  blend_time: 0.5
  hold_time: 1.0
  physics: {solver: Jacobi}
thresholds:
  grasp: {x_min: 0.15, z_max: 0.30}
  return: {z_min: 0.40}
  standing:
    min_waist_height: 0.25
    max_com_outside: 0.05
    max_foot_air_time: 0.1
    no_other_contact: true
    fall_penalty: 0.1
    margins: directional
payload:
  mass: 1.0
  body: box
  in_com: true
cost:
  weights: {hips: 5, torso: 5, shoulders: 5, knees: 0.1, ankles: 0.1}
  default_weight: 1
  limit_torques: true
optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: ags, label: AGS, budget: 2000}
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 30, initial_step: 0.1}
