# An absurdly stiff sole (1e9 N/m per point, no damping) with a 10 ms step: the contact explodes.
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.01, duration: 1.0}
contact:
  soles:
    - {name: sole, frame: foot, length: 0.1, width: 0.05, stiffness: 1e9, damping: 0}
initial:
  base: {position: [0, 0, 0.03]}
