# bad: sensors: unknown key
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
sensors: {gyroscope: {}}
