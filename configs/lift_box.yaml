# The lift-box experiment of Gomes et al. 2019 (Humanoids), Section IV, in one file:
# squat, grasp a 1 kg box on the floor in front, stand up with it. Loaded by
# task::LoadLiftBoxConfig (unknown keys and out-of-range values are errors naming the key).
# Paths are relative to this file. Units: m, s, kg, rad unless the key says otherwise.

robot: ../models/icub                  # robot.yaml + icub.xml (box = mocap body `box`)

demonstrations:
  manifest: ../data/demos/manifest.yaml  # ids r1.. (group straight), s1.. (group bent)
  retargeting:            # Eq. 10 (retarget::RetargetOptions)
    samples: 100          # phase samples per demonstration
    chains: {waist: [leg], com: [leg], hands: [arm, trunk]}  # k = robot / human lengths
    # Eq. 10's "relative position w.r.t. a base link": the hand's motion relative to the
    # pelvis is scaled by k_hands, the pelvis's own motion by k_waist (retarget/retarget.h).
    hands_relative_to: pelvis

# ProMPs (Eqs. 5-9): one ProMP over the four trajectories of every initial set.
promp:
  n_basis: 5              # n_bf (Eq. 14)
  width: 0                # h of Eq. 7; 0 = promp::Basis::DefaultWidth(5) = 0.0124
  ridge: 1.0e-6           # ridge regression lambda per demonstration
  prior_variance: 1.0e-4  # covariance prior, (1 cm)^2

# Which trajectory drives which task axis (world frame). Eqs. 11-12: the right hand
# follows the same X and Z as the left; hand Y, CoM Y, the waist's X, Y... are held or free
# as the controller config says.
# Names are the demonstration columns; the retargeted hands share X and Z (Eqs. 11-12), so
# the right hand's ProMP drives both.
trajectories:
  waist_z: [Waist.z]
  com_x: [CoM.x]
  rhand_x: [LeftHand.x, RightHand.x]
  rhand_z: [LeftHand.z, RightHand.z]

# Eq. 14: the optimized weights, x = [w_waist_z (5); w_com_x (5)], and their bounds.
variables:
  - {trajectory: waist_z, lower: 0.0, upper: 1.0}
  - {trajectory: com_x, lower: -0.5, upper: 0.5}

# Initial sets (Table I): every demonstration alone (ridge fit of that demo, named by its
# manifest id) and the ProMPs of manifest groups.
sets:
  single_demos: true
  combined:
    r_all: [straight]
    s_all: [bent]
    all: [straight, bent]

# The whole-body controller (control::LoadControllerConfig), stack S_1 of Eq. 4: its own file
# (tasks, gains, regularization, limits, the 200 Hz control period).
controller: controller_s1.yaml

rollout:
  physics_dt: 0.001       # s, mj_step (must equal the model's timestep)
  settle_time: 0.3        # s at home before t = 0 (not recorded)
  duration: 4.0           # s, phase z = 0 -> 1
  blend_time: 0.5         # s, references blend from the measured start into the ProMP
  hold_time: 1.0          # s standing at the final references (counted in F)
  # physics: {solver, iterations, tolerance, noslip_iterations, cone, jacobian, warmstart,
  #   integrator, timestep}: MuJoCo settings over icub.xml's (sim/physics.h). None given =
  #   the model file's = configs/reference_physics.yaml. Session 6 compared the candidates
  #   (NOTES.md, `wbmo physics compare`): none cheaper keeps the answers, so none is set.

thresholds:
  grasp: {x_min: 0.15, z_max: 0.30}  # Eqs. 15-16, both hands
  return: {z_min: 0.40}              # Eq. 17, both hands, after the grasp
  # "The robot must be standing up": a fall is what falling is (task/lift_box/simulation.h),
  # the base sinking, another body on the floor, a foot in the air, the CoM far outside the
  # support. No posture limit: a bent pelvis is a posture (`max_waist_tilt_deg` would add one).
  standing:
    min_waist_height: 0.25           # m
    max_com_outside: 0.05            # m beyond the support polygon's edge
    max_foot_air_time: 0.1           # s
    no_other_contact: true           # only the soles may touch the floor
    fall_penalty: 0.1                # added to the margin of a fall's cause per roll-out lost
    margins: directional             # one margin per side, height, contact (lift_box/margins.h)

payload:
  mass: 1.0               # kg, attached when Eqs. 15-16 first hold
  body: box               # the MJCF mocap body drawn as the box (no degrees of freedom)
  in_com: true            # then part of the CoM the CoM task tracks and the margins judge

# Eq. 13 weights v_i by joint group (robot.yaml groups); every other joint: default_weight.
cost:
  weights: {hips: 5, torso: 5, shoulders: 5, knees: 0.1, ankles: 0.1}
  default_weight: 1
  limit_torques: true     # tau of Eq. 13 includes the joint-limit constraint torque (no free load)

# The benchmark campaign (Section IV-B, Table II), read by bench:: (`wbmo benchmark`):
# every initial set x every algorithm x its seeds; each run has a budget of K roll-outs.
optimization:
  convergence_set: all   # Fig. 5 (the paper shows r_2; here r2's retargeted start falls)
  trajectory_set: all    # Figs. 8-9 and the video
  algorithms:
    - {name: ags, label: AGS, budget: 2000}
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 30, initial_step: 0.1}
    # Beyond the paper (issue #15): our constrained Bayesian optimization (optim/
    # bayesian_optimizer.h), a fifth of COBYLA's budget, 10 seeds (its initial design and
    # candidates are random).
    - {name: bo, label: BO, budget: 100, runs: 10}
