# Quick variant of configs/lift_box.yaml: the SAME experiment (robot, demonstrations, ProMPs,
# controller, roll-out, thresholds, cost: everything comes from `base`), with small campaign
# budgets so that `wbmo benchmark --config configs/quick.yaml` ends in about 10 minutes on 2
# cores. Only `optimization` may be given here (task::LoadLiftBoxConfig).
base: lift_box.yaml

optimization:
  convergence_set: all   # Fig. 5 (the paper shows r_2; here r2's retargeted start falls)
  trajectory_set: all    # Figs. 8-9 and the video
  algorithms:
    - {name: ags, label: AGS, budget: 60}
    - {name: cobyla, label: COBYLA, budget: 60}
    - {name: ccmaes, label: CCMA-ES, budget: 60, runs: 5, initial_step: 0.1}
    - {name: bo, label: BO, budget: 60, runs: 2}
