robot: {urdf: ../../../robots/models/paper_pendulum.urdf}
contact:
  soles:
    - {name: sole, frame: sole, grid: [1, 2]}
