# Test fixture: the paper pendulum (the frozen 2.8 kg copy, pendulum_2p8kg.urdf)
# upright on a static floor under the balance controller (2DOF). Symmetric:
# nothing should move, the ZMP stays at the sole centre.
robot: {urdf: pendulum_2p8kg.urdf}
physics: {dt: 0.00025, control_every: 4, duration: 0.5}
contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}
actuators:
  joints:
    hip: {mode: velocity, armature: 0.01}
initial: {settle: true}
controller:
  balance:
    support: [{sole: sole, pitch_joint: hip}]
    axes: [pitch]
    poles: {a: 4, b: 8}
    kind: 2dof
outputs: {sticks_every: 0.1}
