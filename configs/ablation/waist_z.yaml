# Ablation (issue #11, README): today's model with only the waist task's Z controlled and a fall defined physically
# The experiment of ../lift_box.yaml with the overrides below; budgets: COBYLA K = 500 and
# CCMA-ES 5 seeds x K = 500 (run on the set 'all'). Not Table II.
base: ../lift_box.yaml

overrides:
  robot: ../models/icub/robot_home_knee_0.2.yaml       # the home knee -0.2 rad
  thresholds.standing.margins: combined             # one stand margin
  cost.limit_torques: false                         # joint-limit torques are free
  payload.in_com: false                             # the box not in the balance
  demonstrations.retargeting.hands_relative_to: floor  # hands scaled in the floor frame

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 5, initial_step: 0.1}
