# Ablation (issue #11, README): every change of section 2 (= ../lift_box.yaml), with the
# ablation budgets: COBYLA K = 500 and CCMA-ES 5 seeds x K = 500 (run on 'all'). Not Table II.
base: ../lift_box.yaml

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 5, initial_step: 0.1}
