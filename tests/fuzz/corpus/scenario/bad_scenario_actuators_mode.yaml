# bad: actuators mode
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
actuators:
  joints:
    knee: {mode: stepper}
