# pendulum_foot standing on a floor tilting 5 degrees at 1 Hz about y, RK4, a
# velocity-servoed ankle and a position-servoed knee.
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.00025, control_every: 2, integrator: rk4, duration: 0.3}
ground: {kind: tilting, axis: [0, 1, 0], pivot: [0, 0, 0], amplitude_deg: 5, frequency_hz: 1}
contact:
  soles:
    - {name: sole, frame: foot, length: 0.1, width: 0.05, damping: 50, tangential_damping: 50}
actuators:
  joints:
    ankle: {mode: velocity, inertia: 0.002, command: 0.05}
    knee: {mode: position, inertia: 0.002, command: -0.1}
initial:
  base: {position: [0, 0, 0.001], rpy_deg: [0, 0, 0]}
