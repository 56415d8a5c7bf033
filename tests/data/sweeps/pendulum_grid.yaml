# A coarse grid of the moving-floor pendulum for the sweep tests
# (tests/sweep_test.cpp, tests/python/test_sweep.py): 3 amplitudes x 2
# frequencies x 1dof/2dof, 0.5 s each.
base: ../../../scenarios/pendulum_moving_floor_2dof.yaml
set:
  physics.duration: 0.5
parameters:
  - key: ground.amplitude_deg
    range: {start: 0, stop: 20, step: 10}
  - key: ground.frequency_hz
    values: [0.5, 2]
  - key: controller.balance.kind
    values: [1dof, 2dof]
metrics: [fell, foot_lift_time_s, torque_rms_error, fell_reason]
