# Beyond the paper: the 26-DOF humanoid (robots/models/humanoid26.urdf)
# standing on both feet on the pendulum's moving floor — the floor tilts
# +-15 deg at 1 Hz about y through the midpoint of the soles — with pitch
# balance on both ankles (the ankles follow the floor; every other joint holds
# its angle). Format: docs/scenarios.md.
name: humanoid_tilting_floor
description: Standing on a floor tilting +-15 deg at 1 Hz; pitch balance on both ankles

robot:
  urdf: ../robots/models/humanoid26.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4
  duration: 5.0

ground:
  kind: tilting
  axis: [0, 1, 0]
  pivot: [0, 0, 0]          # the midpoint between the soles
  amplitude_deg: 15
  frequency_hz: 1.0

contact:
  soles:
    - {name: l_sole, frame: l_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: l_ft}
    - {name: r_sole, frame: r_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: r_ft}

actuators:
  default: {mode: position, armature: 0.005}
  joints:
    # The balancing ankles: geared velocity servos with K = J/T = 50 N m s/rad.
    l_ankle_pitch: {mode: velocity, armature: 0.005, inertia: 0.2}
    r_ankle_pitch: {mode: velocity, armature: 0.005, inertia: 0.2}

initial:
  settle: true

controller:
  balance:
    support:
      - {sole: l_sole, pitch_joint: l_ankle_pitch}
      - {sole: r_sole, pitch_joint: r_ankle_pitch}
    axes: [pitch]
    poles: {a: 6, b: 12}
    kind: 2dof

outputs:
  sticks_every: 0.25
  view: side

metrics:
  kind: humanoid
