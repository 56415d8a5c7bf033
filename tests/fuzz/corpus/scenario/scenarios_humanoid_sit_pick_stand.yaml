# The paper's first humanoid experiment (Kajita et al., §3.2, Fig. 14) on the
# project's 26-DOF humanoid (robots/models/humanoid26.urdf, 540 mm, 8 kg):
# standing on both feet, the robot sits down, reaches both arms to the floor
# and stands up again. Both ankles balance pitch "in the same manner" (roll is
# not balanced: the robot is stable about x); every other joint is
# position-servoed along minimum-jerk keyframes (docs/robots.md, key poses).
# Format: docs/scenarios.md. Results: docs/paper-reproduction.md.
name: humanoid_sit_pick_stand
description: Sit down, reach to the floor, stand up; pitch balance on both ankles

robot:
  urdf: ../robots/models/humanoid26.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4
  duration: 8.5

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

motion:
  interpolation: minimum_jerk
  keyframes:
    - {t: 0.5, joints: {l_hip_pitch: 0, r_hip_pitch: 0, l_knee_pitch: 0, r_knee_pitch: 0, waist_pitch: 0, l_shoulder_pitch: 0, r_shoulder_pitch: 0}}
    # crouch
    - {t: 2.0, joints: {l_hip_pitch: -0.8, r_hip_pitch: -0.8, l_knee_pitch: 1.4, r_knee_pitch: 1.4, waist_pitch: 0.3, l_shoulder_pitch: -0.3, r_shoulder_pitch: -0.3}}
    # sit, hands near the floor
    - {t: 3.5, joints: {l_hip_pitch: -1.6, r_hip_pitch: -1.6, l_knee_pitch: 2.3, r_knee_pitch: 2.3, waist_pitch: 1.3, l_shoulder_pitch: -1.6, r_shoulder_pitch: -1.6}}
    - {t: 4.5, joints: {l_hip_pitch: -1.6, r_hip_pitch: -1.6, l_knee_pitch: 2.3, r_knee_pitch: 2.3, waist_pitch: 1.3, l_shoulder_pitch: -1.6, r_shoulder_pitch: -1.6}}
    # back up
    - {t: 6.0, joints: {l_hip_pitch: -0.8, r_hip_pitch: -0.8, l_knee_pitch: 1.4, r_knee_pitch: 1.4, waist_pitch: 0.3, l_shoulder_pitch: -0.3, r_shoulder_pitch: -0.3}}
    - {t: 7.5, joints: {l_hip_pitch: 0, r_hip_pitch: 0, l_knee_pitch: 0, r_knee_pitch: 0, waist_pitch: 0, l_shoulder_pitch: 0, r_shoulder_pitch: 0}}

outputs:
  sticks_every: 0.5
  view: side

metrics:
  kind: humanoid
