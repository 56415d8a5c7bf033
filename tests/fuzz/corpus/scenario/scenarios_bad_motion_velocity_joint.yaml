robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
motion:
  keyframes:
    - {t: 1.0, joints: {hip: 0.3}}
