# bad: contact grid of 1
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
contact:
  soles:
    - {name: sole, frame: foot, length: 0.1, width: 0.05, grid: [1, 2]}
