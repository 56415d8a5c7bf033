# Test fixture: the small triangle violation of urdf_policy/triangle_small.urdf
# swinging passively (fixed base): `fulcrum run --balance-inertia` records the
# policy in the log header and `replay` rebuilds the same model from it.
robot: {urdf: ../urdf_policy/triangle_small.urdf, floating: false}
physics: {dt: 0.001, duration: 0.05}
initial: {joints: {knuckle: 0.3}}
outputs: {sticks_every: 0}
metrics: {kind: pendulum}
