base: ../base/lift_box.yaml
base: ../../../../configs/lift_box.yaml
optimization:
  convergence_set: all
