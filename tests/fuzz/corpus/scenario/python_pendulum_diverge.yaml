# A pendulum started at a hip rate above the world's divergence guard
# (max_velocity 1e3 rad/s): the first step diverges (tests/python/test_errors.py).
name: pendulum_diverge
robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
  floating: false
physics:
  duration: 0.01
actuators:
  joints:
    hip: {mode: torque}
initial:
  velocities: {hip: 5000}
