robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.001, duration: 0.1}
pushes:
  - {t: 0.05, link: upper, force: [1, 0]}
