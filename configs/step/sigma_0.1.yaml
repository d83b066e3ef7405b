# Step-size study (issue #11, README; not Table II): the experiment of ../lift_box.yaml with
# COBYLA's initial step set to the CCMA-ES's, 0.1 of the bound ranges (NLopt's own default
# step is used in Table II). The CCMA-ES at 0.1 is Table II's (and the ablation's) own run.
#   wbmo benchmark --config configs/step/sigma_0.1.yaml --out results/step/sigma_0.1 --only-sets all
base: ../lift_box.yaml

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: cobyla, label: COBYLA (step 0.1), budget: 500, initial_step: 0.1}
