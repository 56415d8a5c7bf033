# bad: ground.kind
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
ground: {kind: wavy}
