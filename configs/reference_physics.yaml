# The physics of sessions 1-5 (before session 6 chose cheaper settings, NOTES.md): the
# experiment of lift_box.yaml with MuJoCo's settings back to the model file's (icub.xml:
# MuJoCo 2.2.2's defaults, the Euler integrator, 1 ms). The reference of
# `wbmo physics compare` and of BM_Rollout_LiftBox_ReferencePhysics (bench/rollout_bench.cc);
# its roll-outs equal those before session 6 bit for bit.
base: lift_box.yaml

overrides:
  rollout.physics:
    solver: Newton
    iterations: 100
    tolerance: 1.0e-8
    noslip_iterations: 0
    cone: pyramidal
    jacobian: auto
    warmstart: true
    integrator: Euler
    timestep: 0.001

optimization:
  convergence_set: all
  trajectory_set: all
  algorithms:
    - {name: ags, label: AGS, budget: 2000}
    - {name: cobyla, label: COBYLA, budget: 500}
    - {name: ccmaes, label: CCMA-ES, budget: 500, runs: 30, initial_step: 0.1}
