robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: false}
physics: {dt: 0.001, duration: 0.1}
initial:
  base: {position: [0, 0, 1]}
