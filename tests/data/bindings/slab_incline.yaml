# A slab (slab.urdf) released on a static ground tilted 30 deg about y with
# friction 0.3 (atan 0.3 = 16.7 deg < 30 deg): it slides down on its four
# corners, so its sole is "sliding" (FootContact::Sliding) with all 4 points in
# contact. The bindings' tests (tests/python/test_bindings_agree.py,
# tests/c/c_api_test.c) read the sole's status there.
name: slab_incline
description: Slab sliding down a 30 deg incline on its four corners

robot:
  urdf: slab.urdf
  floating: true

physics:
  dt: 0.00025
  duration: 0.5

ground:
  kind: static
  pose: {position: [0, 0, 0], rpy_deg: [0, 30, 0]}

contact:
  soles:
    - {name: sole, frame: slab, length: 0.2, width: 0.1, grid: [2, 2], friction: 0.3}

initial:
  base: {position: [0, 0, -0.0002], rpy_deg: [0, 30, 0]}
