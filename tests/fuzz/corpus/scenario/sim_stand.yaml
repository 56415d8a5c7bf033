# pendulum_foot with a free-flyer, dropped 2 mm onto a static floor; position-servoed
# ankle and knee; a knee set-point change at 0.3 s and a 0.5 N push at the top at 0.2 s.
description: the log / replay / checkpoint fixture (tests/sim_log_test.cpp)
robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: true}
physics: {dt: 0.00025, control_every: 4, integrator: semi_implicit_euler, duration: 0.5}
ground: {kind: static}
contact:
  soles:
    - {name: sole, frame: foot, placement: {position: [0, 0, 0], rpy_deg: [0, 0, 0]},
       length: 0.1, width: 0.05, grid: [3, 2], stiffness: 20000, damping: 50,
       tangential_stiffness: 20000, tangential_damping: 50, friction: 0.8}
actuators:
  joints:
    ankle: {mode: position, time_constant: 0.004, inertia: 0.002, position_gain: 20, command: 0.0}
    knee: {mode: position, time_constant: 0.004, inertia: 0.002, position_gain: 20, command: 0.0}
commands:
  - {t: 0.3, joint: knee, value: 0.05}
initial:
  joints: {ankle: 0.0, knee: 0.0}
  base: {position: [0, 0, 0.002], quaternion_wxyz: [1, 0, 0, 0]}
pushes:
  - {t: 0.2, duration: 0.05, link: top, force: [0.5, 0, 0], point: [0, 0, 0.52]}
outputs: {sticks_every: 0.1}
