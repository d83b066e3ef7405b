# Ablation (issue #11, README): today's model with only the joint-limit torques counted in F
# The experiment of ../lift_box.yaml with the overrides below; budgets: COBYLA K = 500 and
# CCMA-ES 5 seeds x K = 500 (run on the set 'all'). Not Table II.
base: ../lift_box.yaml

overrides:
  robot: ../models/icub/robot_home_knee_0.2.yaml       # the home knee -0.2 rad
  controller.tasks.Waist.axes: [z, orientation]   # the pelvis orientation held
  thresholds.standing.max_waist_tilt_deg: 45        # tilt > 45 deg = a fall
  thresholds.standing.margins: combined             # one stand margin
  payload.in_com: false                             # the box not in the balance
  demonstrations.retargeting.hands_relative_to: floor  # hands scaled in the floor frame

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 5, initial_step: 0.1}
