# The paper's moving-floor experiment (Kajita et al., Figs. 9-11) on the
# double inverted pendulum with a foot (robots/models/paper_pendulum.urdf):
# the floor tilts +-15 deg at 1 Hz about y through the sole centre while the
# balance controller (eq. 12) and the 1DOF contact-torque controller keep the
# pendulum upright. The format is in docs/scenarios.md.
name: pendulum_moving_floor_1dof
description: Moving floor (+-15 deg, 1 Hz), balance + 1DOF contact-torque control

robot:
  urdf: ../robots/models/paper_pendulum.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4          # controller at 1 kHz
  integrator: semi_implicit_euler
  implicit_servo_damping: true
  duration: 5.0

ground:
  kind: tilting
  axis: [0, 1, 0]
  pivot: [0, 0, 0]          # the sole centre at the initial pose
  amplitude_deg: 15
  frequency_hz: 1.0
  phase_deg: 0

contact:
  soles:
    - name: sole
      frame: sole
      length: 0.10
      width: 0.05
      grid: [2, 2]          # default contact parameters: k_e = 200 N m/rad about y
      sensor_frame: ft

actuators:
  joints:
    hip: {mode: velocity, time_constant: 0.004, armature: 0.01}

initial:
  joints: {hip: 0.0}
  settle: true

controller:
  balance:
    support:
      - {sole: sole, pitch_joint: hip}
    balance: true
    axes: [pitch]
    poles: {a: 4, b: 8}
    kind: 1dof

outputs:
  sticks_every: 0.375       # 3/8 s: the pictures catch the floor at different phases
  view: side

metrics:
  kind: pendulum
