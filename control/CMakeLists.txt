# The paper's controllers and their analysis (transfer functions, contact-torque loops).
add_library(fulcrum_control
  transfer_function.cpp
  torque_analysis.cpp
  torque_controller.cpp
  torque_rig.cpp
  momentum_estimator.cpp
  balance.cpp
  balance_controller.cpp
  trajectory.cpp
)
add_library(fulcrum::control ALIAS fulcrum_control)
target_link_libraries(fulcrum_control PUBLIC fulcrum::engine)
