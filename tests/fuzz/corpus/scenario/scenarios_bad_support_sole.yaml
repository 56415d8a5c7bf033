robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
controller:
  balance:
    support: [{sole: foot, pitch_joint: hip}]
