# bad: initial joint beyond its limit (degrees for radians)
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
initial: {joints: {knee: 45}}
