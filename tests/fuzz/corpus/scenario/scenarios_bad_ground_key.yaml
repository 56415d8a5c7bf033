robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  joints:
    hip: {mode: velocity}
ground: {kind: tilting, amplitude_deg: 15, frequncy_hz: 1}
