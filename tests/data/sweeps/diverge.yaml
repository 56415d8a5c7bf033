# Variant 1 diverges on its first step (a hip rate above the divergence
# guard): a row with its error, not a failed sweep (tests/sweep_test.cpp).
base: ../python/pendulum_diverge.yaml
parameters:
  - key: initial.velocities.hip
    values: [0, 5000, 1]
metrics: [fell, fell_reason, steps]
