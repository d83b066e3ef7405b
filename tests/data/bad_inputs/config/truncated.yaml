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
  control_period: 