# Test fixture (on the frozen 2.8 kg pendulum, pendulum_2p8kg.urdf):
# scenarios/pendulum_moving_floor_2dof.yaml with the floor at 0.25 Hz
# (+-15 deg) and the 1dof contact-torque controller: slow enough for both
# controllers to keep the pendulum up, fast enough to tell them apart.
name: pendulum_floor_slow_1dof

robot:
  urdf: pendulum_2p8kg.urdf
  floating: true

physics:
  dt: 0.00025
  control_every: 4          # controller at 1 kHz
  integrator: semi_implicit_euler
  implicit_servo_damping: true
  duration: 5.0

ground:
  kind: tilting
  axis: [0, 1, 0]
  pivot: [0, 0, 0]          # the sole centre at the initial pose
  amplitude_deg: 15
  frequency_hz: 0.25
  phase_deg: 0

contact:
  soles:
    - name: sole
      frame: sole
      length: 0.10
      width: 0.05
      grid: [2, 2]          # default contact parameters: k_e = 200 N m/rad about y
      sensor_frame: ft

actuators:
  joints:
    hip: {mode: velocity, time_constant: 0.004, armature: 0.01}

initial:
  joints: {hip: 0.0}
  settle: true

controller:
  balance:
    support:
      - {sole: sole, pitch_joint: hip}
    balance: true
    axes: [pitch]
    poles: {a: 4, b: 8}
    kind: 1dof

outputs:
  sticks_every: 0.1
  view: side

metrics:
  kind: pendulum
