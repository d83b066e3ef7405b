base: ../base/lift_box.yaml
rollout:
  duration: 3.0
