# The LCM port (ports/lcm/hk_lcm_port.h) on memq:// only (no network, so parallel CTest runs
# never hear each other): commands in order, bad datagrams counted and dropped, a 10^4 flood,
# outputs and status published, the staleness watchdog, start/stop 20 times; and the servo in
# lockstep closing its loop through the port with an in-process controller. Host builds only.
if(NOT TARGET hk_lcm_port)
  return()
endif()
hk_add_test(test_p_lcmport SOURCES test_p_lcmport.c BUILDS double float fixed LIBS hk_lcm_port)
hk_add_test(test_p_lcmport_loop SOURCES test_p_lcmport_loop.c BUILDS double float fixed LIBS hk_lcm_port)
