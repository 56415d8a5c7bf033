# 48 variants of the moving-floor pendulum (1 s each) for the kill-and-resume
# test (tests/sweep_test.cpp): long enough to be killed half-way.
base: ../../../scenarios/pendulum_moving_floor_2dof.yaml
set:
  physics.duration: 1.0
parameters:
  - key: ground.amplitude_deg
    range: {start: 0, stop: 20, step: 4}
  - key: ground.frequency_hz
    values: [0.5, 1, 2, 3]
  - key: controller.balance.kind
    values: [1dof, 2dof]
metrics: [foot_lift_time_s, torque_rms_error]
