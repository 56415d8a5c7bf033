# bad: physics.duration needs more than 1e9 steps
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 1e-6, duration: 2000}
