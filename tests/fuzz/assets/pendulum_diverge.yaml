# Fuzz asset: the pendulum dropped with a divergence guard so tight that the
# run stops early: its log is a seed with a recorded divergence.
name: fuzz_pendulum_diverge
robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
physics: {dt: 0.0005, control_every: 2, duration: 0.02, max_velocity: 0.05}
contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2]}
actuators:
  default: {mode: position, armature: 0.01}
initial:
  base: {position: [0, 0, 0.3]}
outputs: {sticks_every: 0}
metrics: {kind: pendulum}
