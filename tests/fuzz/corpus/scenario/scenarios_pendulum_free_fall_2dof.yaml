# The paper's zero-torque experiment (Kajita et al., Fig. 12) on the double
# inverted pendulum with a foot (robots/models/paper_pendulum.urdf): the
# desired contact torque is zero throughout (no balance feedback), the
# pendulum starts with its upper link leaning 0.1 rad forward and falls. The
# contact-torque controller should keep the sole's moment, hence the ZMP
# offset, near zero while it falls: this is backdrivability on a solid floor.
# Format: docs/scenarios.md. Results: docs/paper-reproduction.md.
name: pendulum_free_fall_2dof
description: Zero desired contact torque, falling from a 0.1 rad lean, 2DOF contact-torque control

robot:
  urdf: ../robots/models/paper_pendulum.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4          # controller at 1 kHz
  duration: 0.8             # the upper link passes 1 rad at about 0.75 s

contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}

actuators:
  joints:
    hip: {mode: velocity, time_constant: 0.004, armature: 0.01}

initial:
  joints: {hip: 0.1}
  settle: true

controller:
  balance:
    support:
      - {sole: sole, pitch_joint: hip}
    balance: false          # desired contact torque = 0 (no offsets)
    axes: [pitch]
    kind: 2dof

outputs:
  sticks_every: 0.08
  view: side

metrics:
  kind: pendulum
  # Compare the controllers over the same part of the fall: the metrics stop
  # once the CoG leans 10 deg from the vertical over the sole centre (at about
  # 0.35-0.39 s; the run and its figures go on to 0.8 s).
  max_lean_deg: 10
