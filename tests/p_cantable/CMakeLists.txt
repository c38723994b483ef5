# The CAN mapping's text table (ports/socketcan/hk_can_table.h): hk_can_table builds on host and
# ARM Linux (every scalar build), so test_p_cantable runs there. Its tables were written by
# tools/dbc/hk_dbc2c.py --table from tests/p_cansig's DBCs and from servo_bench.dbc / servo_fb.dbc
# here; test_p_cantable_tables checks they are still its output. Regenerate (S = ../p_cansig,
# servo.json = `hilkit dbc servo --json`):
#   hk_dbc2c.py $S/layouts.dbc --table layouts.table
#   hk_dbc2c.py $S/servo_ctl.dbc --plant servo.json --rename voltage_cmd=u_a --node SERVO --table servo_ctl.table
#   hk_dbc2c.py servo_bench.dbc --plant servo.json --rename-file servo_bench.rename --all-inputs --table servo_bench.table
#   hk_dbc2c.py servo_fb.dbc --plant servo.json --strict --table servo_fb.table
if(NOT TARGET hk_can_table)
  return()
endif()
hk_add_test(test_p_cantable SOURCES test_p_cantable.c BUILDS double float fixed LIBS hk_can_table)
if(TARGET test_p_cantable)
  target_include_directories(test_p_cantable PRIVATE ${PROJECT_SOURCE_DIR}/tests/p_cansig)
  target_compile_definitions(test_p_cantable PRIVATE HK_CANTABLE_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
# no heap while loading, refusing and binding (hk_heapwatch defines the allocator: not under ASan)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_cantable_noheap SOURCES test_p_cantable_noheap.c ../support/hk_heapwatch.c
    BUILDS double float fixed LIBS hk_can_table)
  if(TARGET test_p_cantable_noheap)
    target_compile_definitions(test_p_cantable_noheap PRIVATE HK_CANTABLE_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endif()
# a table-bound mapping as the runner's second port, LCM off (host builds, where the runner is)
if(TARGET hk_lcm_run)
  hk_add_test(test_p_cantable_run SOURCES test_p_cantable_run.c BUILDS double float fixed LIBS hk_can_table hk_lcm_run)
  if(TARGET test_p_cantable_run)
    target_compile_definitions(test_p_cantable_run PRIVATE HK_CANTABLE_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endif()

# against cantools (host double builds with the venv of tools/pyenv.sh, as tests/p_cansig):
#   test_p_cantable_cantools: tests/p_cansig/cansig_xcheck.c compiled against layouts.table
#     loaded at run time (xcheck/layouts_build.h) and driven by cansig_xcheck.py: every layout
#     packed by hilkit and decoded by cantools and the reverse, exactly as for the header;
#   test_p_cantable_tables: the checked-in tables are hk_dbc2c.py's output, every field of
#     them read back equal to what cantools loads from the DBC, refusals write no table.
if(CMAKE_CROSSCOMPILING OR NOT HK_SCALAR STREQUAL "double" OR NOT TARGET hk_can_map)
  return()
endif()
set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings and cantools (tools/pyenv.sh)")
if(NOT EXISTS ${HK_PYENV}/bin/python AND NOT "$ENV{CI}" STREQUAL "true")
  message(STATUS "p_cantable: no venv at ${HK_PYENV} (bash tools/pyenv.sh): the cantools comparisons are not registered")
  return()
endif()
set(xsrc ${PROJECT_SOURCE_DIR}/tests/p_cansig)
add_executable(cantable_xcheck ${xsrc}/cansig_xcheck.c ${CMAKE_CURRENT_SOURCE_DIR}/xcheck/cantable_shim.c
  ${PROJECT_SOURCE_DIR}/tools/hilkit/dbc.c)
target_compile_definitions(cantable_xcheck PRIVATE HK_LAYOUTS_BUILD)
target_include_directories(cantable_xcheck PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/xcheck ${PROJECT_SOURCE_DIR}/tools/hilkit)
target_link_libraries(cantable_xcheck PRIVATE hk_can_table hk_can_map hk_models hk_kernel hk_options m)
set(run ${xsrc}/with_pyenv.sh ${HK_PYENV})
add_test(NAME test_p_cantable_cantools COMMAND bash ${run} ${xsrc}/cansig_xcheck.py $<TARGET_FILE:cantable_xcheck>
  ${xsrc}/layouts.dbc ${CMAKE_CURRENT_BINARY_DIR}/xcheck)
add_test(NAME test_p_cantable_tables COMMAND bash ${run} ${CMAKE_CURRENT_SOURCE_DIR}/tables_check.py
  $<TARGET_FILE:cantable_xcheck> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tables)
set_tests_properties(test_p_cantable_cantools test_p_cantable_tables PROPERTIES TIMEOUT 300)
set_tests_properties(test_p_cantable_cantools PROPERTIES ENVIRONMENT "HK_CAN_TABLE=${CMAKE_CURRENT_SOURCE_DIR}/layouts.table")
