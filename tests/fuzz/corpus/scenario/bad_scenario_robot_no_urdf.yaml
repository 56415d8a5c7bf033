# bad: robot.urdf missing
robot: {floating: true}
