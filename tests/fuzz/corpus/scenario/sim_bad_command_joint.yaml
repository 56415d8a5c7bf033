robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.001, duration: 0.1}
actuators:
  joints:
    knee: {mode: torque}
commands:
  - {t: 0.05, joint: ankle, value: 1.0}
