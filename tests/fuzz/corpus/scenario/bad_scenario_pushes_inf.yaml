# bad: pushes force infinite
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
pushes:
  - {t: 0.1, link: upper, force: [.inf, 0, 0]}
