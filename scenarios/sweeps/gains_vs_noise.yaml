# Study 3 (docs/sweeps.md): the balance poles against sensor noise. The
# humanoid on one leg with the 0.6 N s push of scenarios/humanoid_push_one_leg.yaml;
# the balance controller's poles {a, b} (b = 2a, the gains from eq. 12's pole
# placement) x the noise level of the force/torque sensors and the gyro
# (zero-mean Gaussian, standard deviations per axis; level 1 = 2 N, 0.2 N m,
# 0.02 rad/s). Which poles keep the robot up, and how far does the CoG stray?
#   build/apps/fulcrum sweep scenarios/sweeps/gains_vs_noise.yaml --out out/gains_vs_noise
name: gains_vs_noise
base: ../humanoid_push_one_leg.yaml
set:
  physics.duration: 2.5
  sensors.noise.seed: 1
parameters:
  - zip:
      - {key: controller.balance.poles.a, values: [2, 3, 4, 6, 8, 10, 12]}
      - {key: controller.balance.poles.b, values: [4, 6, 8, 12, 16, 20, 24]}
  - zip:
      - {key: sensors.noise.force, values: [0, 0.5, 1, 2, 4, 8]}
      - {key: sensors.noise.torque, values: [0, 0.05, 0.1, 0.2, 0.4, 0.8]}
      - {key: sensors.noise.gyro, values: [0, 0.005, 0.01, 0.02, 0.04, 0.08]}
metrics: [fell, fell_reason, com_max_offset_m, angular_momentum_rms, torque_rms_error]
