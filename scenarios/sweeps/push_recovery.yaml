# Study 2 (docs/sweeps.md): the push recovery region of the 26-DOF humanoid on
# its right leg (scenarios/humanoid_push_one_leg.yaml): a 10 ms push on the
# torso at t = 1 s, by impulse magnitude x horizontal direction (0 deg: +x,
# forward; 90 deg: +y, to the robot's left), with the 2DOF contact-torque
# loop and with the 1DOF one. Which pushes does the ankle alone recover from?
# 15 x 24 x 2 = 720 variants of 2.5 s.
#   build/apps/fulcrum sweep scenarios/sweeps/push_recovery.yaml --out out/push_recovery
name: push_recovery
base: ../humanoid_push_one_leg.yaml
set:
  physics.duration: 2.5
  pushes[0]: {t: 1.0, duration: 0.01, link: torso, impulse: 0.6, direction_deg: 0, offset: [0, 0, 0.05]}
parameters:
  - key: pushes[0].impulse
    range: {start: 0.25, stop: 2.0, step: 0.125}
  - key: pushes[0].direction_deg
    range: {start: 0, stop: 345, step: 15}
  - key: controller.balance.kind
    values: [1dof, 2dof]
metrics: [fell, fell_reason, fell_time_s, com_max_offset_m, angular_momentum_rms]
