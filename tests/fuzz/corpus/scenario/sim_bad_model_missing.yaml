robot: {urdf: no_such_robot.urdf}
physics: {dt: 0.001, duration: 0.1}
