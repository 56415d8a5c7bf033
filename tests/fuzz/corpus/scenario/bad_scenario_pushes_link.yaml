# bad: push on an unknown link
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
pushes:
  - {t: 0.1, link: head, force: [1, 0, 0]}
