# bad: initial joint NaN
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
initial: {joints: {knee: .nan}}
