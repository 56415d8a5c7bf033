# Test fixture: the paper pendulum (the frozen 2.8 kg copy,
# pendulum_2p8kg.urdf) released 0.5 m above the floor: it falls freely for the
# whole (short) run, the sole never touches.
robot: {urdf: pendulum_2p8kg.urdf}
physics: {dt: 0.00025, control_every: 4, duration: 0.2}
contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2]}
actuators:
  default: {mode: position, armature: 0.01}
initial:
  base: {position: [0, 0, 0.5]}
metrics:
  kind: pendulum
  fell: {max_airborne_s: 0.1}
