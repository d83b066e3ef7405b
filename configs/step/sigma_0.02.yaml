# Step-size study (issue #11, README; not Table II): both COBYLA and the (1+1)-CMA-ES with an
# initial step of 0.02 of the bound ranges, 5x smaller than the paper's 0.1, so that the two
# are compared at the same step. 5 CCMA-ES seeds, K = 500.
#   wbmo benchmark --config configs/step/sigma_0.02.yaml --out results/step/sigma_0.02 --only-sets all
base: ../lift_box.yaml

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: cobyla, label: COBYLA (step 0.02), budget: 500, initial_step: 0.02}
    - {name: ccmaes, label: CCMA-ES (sigma 0.02), budget: 500, runs: 5, initial_step: 0.02}
