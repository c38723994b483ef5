# External controllers of the servo plant, each its own process over liblcm (host builds only:
# hk_lcm_types exists where liblcm does). pid_servo.py is the same controller in Python (run
# with tools/pyenv.sh's interpreter and PYTHONPATH=${HK_LCM_PYTHONPATH}).
# hk_pid_servo_can: the same controller over SocketCAN (hk_pid_law.h), where the CAN glue builds
# (host and ARM Linux); it needs no LCM
if(TARGET hk_can_glue)
  add_executable(hk_pid_servo_can hk_pid_servo_can.c)
  target_link_libraries(hk_pid_servo_can PRIVATE hk_can_glue hk_models hk_kernel hk_options m)
endif()
if(NOT TARGET hk_lcm_types)
  return()
endif()
add_executable(hk_pid_servo hk_pid_servo.c)
target_link_libraries(hk_pid_servo PRIVATE hk_lcm_types hk_options m)
