# bad: balance support sole unknown
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
contact:
  soles:
    - {name: sole, frame: foot, length: 0.1, width: 0.05}
actuators:
  joints:
    ankle: {mode: velocity}
controller:
  balance:
    support:
      - {sole: toe, pitch_joint: ankle}
