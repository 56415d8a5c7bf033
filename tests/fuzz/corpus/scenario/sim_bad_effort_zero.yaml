# The knee of effort_zero.urdf has <limit effort="0">: a servo on it is refused.
robot: {urdf: effort_zero.urdf, floating: false}
physics: {dt: 0.001, duration: 0.1}
actuators:
  joints:
    knee: {mode: position}
