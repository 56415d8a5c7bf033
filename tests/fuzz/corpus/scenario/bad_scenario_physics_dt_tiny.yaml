# bad: physics.dt below 1 us
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 1e-8}
