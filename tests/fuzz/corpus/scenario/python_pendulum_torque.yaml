# The paper's pendulum with a foot (robots/models/paper_pendulum.urdf) standing
# on its sole, its hip driven by a torque source and no controller of the
# scenario's own: tests/python/test_simulation.py closes the loop in Python (a
# PD on the hip through Simulation.step1/step2) and checks that it holds the
# upper link up, where zero torque lets it fall.
name: pendulum_torque
description: Pendulum with a foot, torque-mode hip, for controllers written in Python

robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4          # controller at 1 kHz
  duration: 2.0

contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}

actuators:
  joints:
    hip: {mode: torque, armature: 0.01}

initial:
  joints: {hip: 0.05}
  settle: true
