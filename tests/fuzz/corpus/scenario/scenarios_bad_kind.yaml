robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
controller:
  balance:
    support: [{sole: sole, pitch_joint: hip}]
    kind: 3dof
