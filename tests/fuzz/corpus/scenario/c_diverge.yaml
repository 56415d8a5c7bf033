# C API test fixture: a push far beyond anything physical (1e8 N for 10 ms on
# the upper link) drives the velocities past the world's divergence guard, so
# stepping stops with a divergence status and a message.
name: c_api_diverge
description: A push that makes the simulation diverge (C API fixture)

robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
  floating: true

physics:
  dt: 0.00025
  duration: 0.1

contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2]}

actuators:
  joints:
    hip: {mode: velocity, armature: 0.01}

initial:
  settle: true

pushes:
  - {t: 0.01, duration: 0.01, link: upper, force: [1e8, 0, 0]}
