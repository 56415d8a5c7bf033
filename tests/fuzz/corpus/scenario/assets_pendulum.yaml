# Fuzz asset: the paper pendulum on the tilting floor, 2DOF contact torque
# control, with a push: a short run whose log and checkpoints are seeds of
# fuzz_log and fuzz_checkpoint (tests/fuzz/make_seeds.cpp). Paths are relative
# to this folder: the fuzz targets run in it.
name: fuzz_pendulum
robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
  floating: true
physics: {dt: 0.00025, control_every: 4, duration: 0.01}
ground: {kind: tilting, axis: [0, 1, 0], pivot: [0, 0, 0], amplitude_deg: 15, frequency_hz: 1.0}
contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}
actuators:
  joints:
    hip: {mode: velocity, time_constant: 0.004, armature: 0.01}
initial:
  joints: {hip: 0.05}
  settle: true
controller:
  balance:
    support:
      - {sole: sole, pitch_joint: hip}
    balance: true
    axes: [pitch]
    poles: {a: 4, b: 8}
    kind: 2dof
pushes:
  - {t: 0.002, duration: 0.002, link: upper, force: [5, 0, 0]}
outputs: {sticks_every: 0}
metrics: {kind: pendulum}
