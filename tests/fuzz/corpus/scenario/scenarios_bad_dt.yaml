robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
physics: {dt: -1}
