# fulcrum_find_mujoco(): finds MuJoCo quietly and sets FULCRUM_HAVE_MUJOCO.
# MuJoCo 2.2.2's exported include list names /usr/include/libqhull_r/: entries
# that do not exist are dropped, so a missing libqhull-dev does not break the
# configure. Safe to call more than once.
macro(fulcrum_find_mujoco)
  find_package(mujoco QUIET)
  set(FULCRUM_HAVE_MUJOCO OFF)
  if(mujoco_FOUND AND TARGET mujoco::mujoco)
    set(FULCRUM_HAVE_MUJOCO ON)
    get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    if(_mj_inc)
      set(_mj_inc_ok "")
      foreach(_d IN LISTS _mj_inc)
        if(EXISTS "${_d}")
          list(APPEND _mj_inc_ok "${_d}")
        endif()
      endforeach()
      set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
    endif()
  endif()
endmacro()
