# Fuzz asset (scenario seed with the most keys): the 26-DOF humanoid standing on both feet, pitch balance on
# both ankles (velocity servos), every other joint a position servo; it raises
# both arms forward and gets a small push on the torso.
robot: {urdf: ../../../robots/models/humanoid26.urdf}
physics: {dt: 0.00025, control_every: 4, duration: 0.004}
contact:
  soles:
    - {name: left, frame: l_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: l_ft}
    - {name: right, frame: r_sole, length: 0.10, width: 0.06, grid: [2, 2], sensor_frame: r_ft}
actuators:
  default: {mode: position, armature: 0.01, position_gain: 50}
  joints:
    l_ankle_pitch: {mode: velocity}
    r_ankle_pitch: {mode: velocity}
initial: {settle: false}
controller:
  balance:
    support:
      - {sole: left, pitch_joint: l_ankle_pitch}
      - {sole: right, pitch_joint: r_ankle_pitch}
    axes: [pitch]
    poles: {a: 4, b: 8}
    kind: 2dof
motion:
  interpolation: minimum_jerk
  keyframes:
    - {t: 0.6, joints: {l_shoulder_pitch: "-20 deg", r_shoulder_pitch: "-20 deg"}}
pushes:
  - {t: 0.2, duration: 0.05, link: torso, force: [2, 0, 0], offset: [0, 0, 0.05]}
outputs: {sticks_every: 0.25, view: front}
