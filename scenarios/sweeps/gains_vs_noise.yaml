# Study 3 (docs/sweeps.md): the balance poles against sensor noise. The
# humanoid on one leg (scenarios/humanoid_push_one_leg.yaml) pushed forward
# with 1.2 N s (10 ms on the torso at t = 1 s, inside the 2DOF loop's recovered
# region of push_recovery.yaml), the 2DOF loop; the balance controller's poles
# {a, b} (b = 2a; the gains follow from them by pole placement, docs/control.md)
# x the noise of the force/torque sensors and the gyro (zero-mean Gaussian
# standard deviations per axis, zipped into one level: force 0..128 N, torque
# = force / 10 N m, gyro = force / 100 rad/s) x three noise seeds. Which poles
# keep the robot up, at which noise, and how far does the CoG stray?
# 10 x 8 x 3 = 240 variants of 2.5 s.
#   build/apps/fulcrum sweep scenarios/sweeps/gains_vs_noise.yaml --out out/gains_vs_noise
name: gains_vs_noise
base: ../humanoid_push_one_leg.yaml
set:
  physics.duration: 2.5
  pushes[0]: {t: 1.0, duration: 0.01, link: torso, impulse: 1.2, direction_deg: 0, offset: [0, 0, 0.05]}
parameters:
  - zip:
      - {key: controller.balance.poles.a, values: [1, 1.5, 2, 3, 4, 6, 8, 12, 16, 24]}
      - {key: controller.balance.poles.b, values: [2, 3, 4, 6, 8, 12, 16, 24, 32, 48]}
  - zip:
      - {key: sensors.noise.force, values: [0, 2, 4, 8, 16, 32, 64, 128]}
      - {key: sensors.noise.torque, values: [0, 0.2, 0.4, 0.8, 1.6, 3.2, 6.4, 12.8]}
      - {key: sensors.noise.gyro, values: [0, 0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.28]}
  - key: sensors.noise.seed
    values: [1, 2, 3]
metrics: [fell, fell_reason, com_max_offset_m, angular_momentum_rms, torque_rms_error]
