# Study 1 (docs/sweeps.md): the backdrivability map. The paper's moving-floor
# experiment (Figs. 9-11: one floor motion, +-15 deg at 1 Hz) turned into a
# region: the pendulum on the tilting floor over amplitude x frequency, with
# the 1DOF and the 2DOF contact-torque controller. Where does each keep the
# foot flat (foot_lift_time_s = 0), and how well does it track the desired
# contact torque (torque_rms_error)? 21 x 15 x 2 = 630 variants of 5 s.
#   build/apps/fulcrum sweep scenarios/sweeps/backdrive_map.yaml --out out/backdrive_map
name: backdrive_map
base: ../pendulum_moving_floor_2dof.yaml
set:
  physics.duration: 5.0
parameters:
  - key: ground.amplitude_deg
    range: {start: 0, stop: 20, step: 1}
  - key: ground.frequency_hz
    range: {start: 0.2, stop: 3.0, step: 0.2}
  - key: controller.balance.kind
    values: [1dof, 2dof]
metrics: [fell, foot_lift_time_s, torque_rms_error, zmp_max_offset_m]
