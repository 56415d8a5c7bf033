# bad: outputs signal group
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
outputs: {signals: [torque, voltage]}
