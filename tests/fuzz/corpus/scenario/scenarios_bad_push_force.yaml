robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
pushes:
  - {t: 1, link: upper, force: [1, 0], offset: [0, 0, 0.2]}
