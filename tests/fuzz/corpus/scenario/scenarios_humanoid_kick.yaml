# The paper's second humanoid experiment (Kajita et al., §3.2, Fig. 15) on the
# project's 26-DOF humanoid (robots/models/humanoid26.urdf): standing on the
# right leg alone, the left leg makes a full swing — back, through, and a kick
# forward — while the right ankle alone balances in 3D (pitch and roll). The
# waist and arms swing against the leg for looks. Every joint but the right
# ankle is position-servoed along minimum-jerk keyframes.
# Format: docs/scenarios.md. Results: docs/paper-reproduction.md.
name: humanoid_kick
description: One-leg kick; 3D balance with the right ankle only

robot:
  urdf: ../robots/models/humanoid26.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4
  duration: 3.5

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

motion:
  interpolation: minimum_jerk
  keyframes:
    # lifted, weight on the right leg
    - {t: 0.5, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -0.5, l_knee_pitch: 1.0, l_ankle_pitch: -0.5}}
    # back swing
    - {t: 0.9, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: 0.5, l_knee_pitch: 1.2, l_ankle_pitch: 0.0, waist_pitch: 0.2, l_shoulder_pitch: -0.6, r_shoulder_pitch: 0.6}}
    # passing under the hip, knee bent (clears the floor)
    - {t: 1.2, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -0.3, l_knee_pitch: 1.3, l_ankle_pitch: -0.4}}
    # kick: the leg stretched forward
    - {t: 1.6, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -1.0, l_knee_pitch: 0.1, l_ankle_pitch: 0.3, waist_pitch: -0.3, l_shoulder_pitch: 0.6, r_shoulder_pitch: -0.6}}
    # back to the lifted pose
    - {t: 2.3, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -0.5, l_knee_pitch: 1.0, l_ankle_pitch: -0.5}}
    # hold
    - {t: 3.0, joints: {l_hip_roll: 0.25, r_hip_roll: 0.25, l_ankle_roll: -0.25, r_shoulder_roll: -0.3, l_hip_pitch: -0.5, l_knee_pitch: 1.0, l_ankle_pitch: -0.5}}

outputs:
  sticks_every: 0.25
  view: side

metrics:
  kind: humanoid
