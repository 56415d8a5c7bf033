robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 1e-9, duration: 0.1}
