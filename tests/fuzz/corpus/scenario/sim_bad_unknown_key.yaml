robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: true}
physics: {dt: 0.001, durration: 1.0}
