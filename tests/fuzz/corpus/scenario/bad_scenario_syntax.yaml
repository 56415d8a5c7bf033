# bad: YAML syntax
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
physics: {dt: 0.001
