# The ball dropped from 10 cm onto the floor with robot.collisions: it comes to
# rest at its static sink m g / k = 9.81e-5 m (docs/contact.md).
name: ball_drop
robot: {urdf: ball.urdf, floating: true, collisions: true}
physics: {dt: 0.0001, duration: 1.0}
contact:
  geometry: {stiffness: 1.0e5, damping: 300, tangential_stiffness: 1.0e5, tangential_damping: 300}
initial:
  base: {position: [0, 0, 0.15]}
