# Study 1 (docs/sweeps.md): the backdrivability map. The paper's moving-floor
# experiment (Figs. 9-11: one floor motion, +-15 deg at 1 Hz) turned into a
# region: the pendulum on the tilting floor over amplitude x frequency, with
# the 1DOF and the 2DOF contact-torque controller. Where does each keep the
# foot flat (foot_lift_time_s = 0), and how well does it track the desired
# contact torque (torque_rms_error)?
#   build/apps/fulcrum sweep scenarios/sweeps/backdrive_map.yaml --out out/backdrive_map
name: backdrive_map
base: ../pendulum_moving_floor_2dof.yaml
set:
  physics.duration: 5.0
parameters:
  - key: ground.amplitude_deg
    range: {start: 0, stop: 20, step: 2.5}
  - key: ground.frequency_hz
    values: [0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0]
  - key: controller.balance.kind
    values: [1dof, 2dof]
metrics: [fell, foot_lift_time_s, torque_rms_error, zmp_max_offset_m]
