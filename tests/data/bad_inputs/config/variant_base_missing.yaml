base: ../base/quick.yaml
optimization:
  convergence_set: all
