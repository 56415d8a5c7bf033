# Test fixture: the paper pendulum (the frozen 2.8 kg copy,
# pendulum_2p8kg.urdf) 0.5 m above the floor, held up by a push of exactly M g
# = 2.8 kg x 9.81 m/s^2 on the upper link's centre of mass (offset in the link
# frame) plus 1 N forward: no net vertical force, so the centre of gravity
# keeps its height.
robot: {urdf: pendulum_2p8kg.urdf}
physics: {dt: 0.00025, control_every: 4, duration: 0.2}
contact:
  soles:
    - {name: sole, frame: sole}
actuators:
  default: {mode: position, armature: 0.01}
initial:
  base: {position: [0, 0, 0.5]}
pushes:
  - {t: 0, duration: 1.0, link: upper, force: [1, 0, 27.468], offset: [0, 0, 0.2]}
metrics: {fell: {max_airborne_s: 10}}
