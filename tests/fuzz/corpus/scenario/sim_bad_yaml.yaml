robot: {urdf: x.urdf
physics: {dt: 0.001, duration: }
