# bad: metrics kind
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
metrics: {kind: quadruped}
