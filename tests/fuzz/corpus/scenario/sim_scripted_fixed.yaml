# The fixed-base pendulum_foot (no sole), a torque-driven ankle, a passive knee,
# a scripted ground nobody touches and a push on the upper link.
robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: false}
physics: {dt: 0.001, control_every: 1, duration: 0.2}
ground:
  kind: scripted
  keys:
    - {t: 0.0, position: [0, 0, -0.1]}
    - {t: 0.1, position: [0, 0, -0.09], rpy_deg: [0, 1.1459155902616465, 0]}
    - {t: 0.2, position: [0, 0, -0.1]}
actuators:
  joints:
    ankle: {mode: torque, command: 0.5}
    knee: {mode: passive}
commands:
  - {t: 0.05, joint: ankle, value: -0.5}
initial:
  joints: {ankle: 0.1, knee: -0.2}
  velocities: {knee: 0.3}
pushes:
  - {t: 0.1, duration: 0.02, link: upper, force: [0, 0, -3], point: [0.1, 0, 0.3], torque: [0, 0.1, 0]}
