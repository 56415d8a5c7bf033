robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
physics: {dt: 0.001}
physics: {dt: 0.002}
