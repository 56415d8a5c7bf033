# bad: unknown top-level key
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physic: {dt: 0.001}
