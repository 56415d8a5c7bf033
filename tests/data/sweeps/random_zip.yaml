# Seeded draws zipped into one axis, times a list (tests/sweep_test.cpp).
base: ../../../scenarios/pendulum_moving_floor_2dof.yaml
set:
  physics.duration: 0.05
parameters:
  - zip:
      - {key: ground.amplitude_deg, random: uniform, low: 0, high: 20, count: 4, seed: 7}
      - {key: ground.frequency_hz, random: normal, mean: 1, std: 0.1, count: 4, seed: 8}
  - key: sensors.noise.seed
    random: integer
    low: 1
    high: 1000
    count: 2
    seed: 9
metrics: [foot_lift_time_s]
