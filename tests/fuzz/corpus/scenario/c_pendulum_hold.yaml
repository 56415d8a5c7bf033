# C API test fixture (tests/c/c_api_test.c): the paper's pendulum with a foot
# (robots/models/paper_pendulum.urdf) standing on its sole, the upper link
# leaning 0.1 rad forward, the hip driven by a torque source. The scenario has
# no controller of its own (the torque command is 0, so the upper link falls);
# the test's external PD controller, written in C, holds it up. A small push
# on the upper link at 0.5 s tests that step1/step2 apply the pushes exactly
# as a whole step does.
name: c_api_pendulum_hold
description: Paper pendulum on its foot, torque-driven hip, no controller (C API fixture)

robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4
  duration: 2.0

contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}

actuators:
  joints:
    hip: {mode: torque, armature: 0.01}

initial:
  joints: {hip: 0.1}
  settle: true

pushes:
  - {t: 0.5, duration: 0.05, link: upper, force: [4, 0, 0], offset: [0, 0, 0.3]}
