robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.001, duration: 0.1}
actuators:
  joints:
    hip: {mode: torque}
