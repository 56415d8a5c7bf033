# Test fixture: the paper pendulum (the frozen 2.8 kg copy,
# pendulum_2p8kg.urdf) on a static floor, no balance controller, the hip servo
# in position mode holding 0.05 rad: it comes to rest leaning forward, the ZMP
# under the centre of gravity.
robot: {urdf: pendulum_2p8kg.urdf}
physics: {dt: 0.00025, control_rate_hz: 1000, duration: 3.0}
contact:
  soles:
    - {name: sole, frame: sole, length: 0.10, width: 0.05, grid: [2, 2], sensor_frame: ft}
actuators:
  default: {mode: position, armature: 0.01, position_gain: 50}
initial:
  joints: {hip: 0.05}
  settle: true
metrics: {kind: pendulum}
outputs: {sticks_every: 0}
