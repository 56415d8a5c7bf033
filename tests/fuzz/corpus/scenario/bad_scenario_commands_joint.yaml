# bad: commands on a joint without an actuator
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
commands:
  - {t: 0.1, joint: knee, value: 1}
