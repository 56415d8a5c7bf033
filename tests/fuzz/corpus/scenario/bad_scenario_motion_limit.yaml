# bad: motion keyframe beyond the joint limit
robot: {urdf: ../../../robots/models/pendulum_foot.urdf}
actuators: {default: {mode: position}}
motion:
  keyframes:
    - {t: 0.1, joints: {knee: 3.0}}
