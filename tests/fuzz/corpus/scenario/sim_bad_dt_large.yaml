robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.02, duration: 0.1}
