# C API test fixture: an unknown top-level key, which the loader refuses.
name: c_api_bad_key
robot:
  urdf: ../../../robots/models/paper_pendulum.urdf
no_such_section: 1
