# Beyond the paper: push recovery on one leg. The 26-DOF humanoid
# (robots/models/humanoid26.urdf) stands on its right leg in the kick's
# starting pose (left foot lifted); at t = 1 s the torso is pushed forward with
# 60 N for 10 ms (0.6 N s), and the right ankle alone (pitch and roll) brings
# the angular momentum and the CoG back. Format: docs/scenarios.md.
name: humanoid_push_one_leg
description: Standing on the right leg, a 0.6 N s push on the torso; 3D balance with the right ankle only

robot:
  urdf: ../robots/models/humanoid26.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4
  duration: 3.0

contact:
  soles:
    - {name: l_sole, frame: l_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: l_ft}
    - {name: r_sole, frame: r_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: r_ft}

actuators:
  default: {mode: position, armature: 0.005}
  joints:
    # The balancing ankle: geared velocity servos with K = J/T = 50 N m s/rad.
    r_ankle_pitch: {mode: velocity, armature: 0.005, inertia: 0.2}
    r_ankle_roll: {mode: velocity, armature: 0.005, inertia: 0.2}

initial:
  # Weight on the right leg (hip and ankle rolls 0.25 rad keep the soles flat),
  # the left foot lifted 29 mm (docs/robots.md, key pose kick_lift).
  joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -0.5, l_knee_pitch: 1.0, l_ankle_pitch: -0.5, r_ankle_roll: -0.25}
  settle: true

controller:
  balance:
    support:
      - {sole: r_sole, pitch_joint: r_ankle_pitch, roll_joint: r_ankle_roll}
    axes: [pitch, roll]
    poles: {a: 6, b: 12}
    kind: 2dof

pushes:
  - {t: 1.0, duration: 0.01, link: torso, force: [60, 0, 0], offset: [0, 0, 0.05]}

outputs:
  sticks_every: 0.25
  view: side

metrics:
  kind: humanoid
