robot: {urdf: ../../../robots/models/pendulum_foot.urdf, floating: true}
physics: {dt: 0.001, duration: 0.1}
contact:
  soles:
    - {name: sole, frame: foot, length: 0.1, width: 0.05, stiffness: .nan}
