# The CAN mapping's text table (ports/socketcan/hk_can_table.h): hk_can_table builds on host and
# ARM Linux (every scalar build), so test_p_cantable runs there. Its tables were written by
# tools/dbc/hk_dbc2c.py --table (regenerate: see tables_check.py, which checks they are still
# the tool's output) from tests/p_cansig's DBCs and from servo_bench.dbc / servo_fb.dbc here.
if(NOT TARGET hk_can_table)
  return()
endif()
hk_add_test(test_p_cantable SOURCES test_p_cantable.c BUILDS double float fixed LIBS hk_can_table)
if(TARGET test_p_cantable)
  target_include_directories(test_p_cantable PRIVATE ${PROJECT_SOURCE_DIR}/tests/p_cansig)
  target_compile_definitions(test_p_cantable PRIVATE HK_CANTABLE_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
# a table-bound mapping as the runner's second port, LCM off (host builds, where the runner is)
if(TARGET hk_lcm_run)
  hk_add_test(test_p_cantable_run SOURCES test_p_cantable_run.c BUILDS double float fixed LIBS hk_can_table hk_lcm_run)
  if(TARGET test_p_cantable_run)
    target_compile_definitions(test_p_cantable_run PRIVATE HK_CANTABLE_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endif()
