# A slice of the full campaign (configs/lift_box.yaml) for wall-time comparisons of two builds
# (issue #15): the paper's budgets and every algorithm of Table II, fewer CCMA-ES seeds. Run
# with `--only-sets all`: AGS (2000) + COBYLA (500) + CCMA-ES seeds 1-10 (5000) = 7,500
# roll-outs, the units all/ags/seed-1, all/cobyla/seed-1 and all/ccmaes/seed-1..10 of the full
# campaign. Timing only: its results are those units' (same config apart from the seed count).
base: lift_box.yaml

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: ags, label: AGS, budget: 2000}
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 10, initial_step: 0.1}
