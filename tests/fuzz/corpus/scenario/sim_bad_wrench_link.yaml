robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: false}
physics: {dt: 0.001, duration: 0.1}
pushes:
  - {t: 0.05, link: foot, force: [1, 0, 0]}
