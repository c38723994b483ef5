# CAN signals and mappings (ports/socketcan/hk_can_sig.h, hk_can_map.h) and the DBC tools.
# test_p_cansig: every scalar build and target (bare metal included: the signal code is pure C);
# the tables come from layouts_gen.h and servo_ctl_gen.h, which tools/dbc/hk_dbc2c.py wrote
# (regenerate: hk_dbc2c.py layouts.dbc --name hk_layouts --out layouts_gen.h; hk_dbc2c.py
# servo_ctl.dbc --plant <(hilkit dbc servo --json) --rename voltage_cmd=u_a --node SERVO --name
# hk_servo_ctl --out servo_ctl_gen.h) and test_p_cansig_dbc2c checks are still its output.
# The cantools comparisons need the venv of tools/pyenv.sh (HK_PYENV): host double builds,
# registered when the venv exists and always under CI=true (their command makes it first).

# ports/socketcan/CMakeLists.txt stops before sig.cmake where it builds no port (bare metal, no
# linux/can headers): the signal libraries are made here then
if(NOT TARGET hk_can_sig)
  include(${PROJECT_SOURCE_DIR}/ports/socketcan/sig.cmake)
endif()

hk_add_test(test_p_cansig SOURCES test_p_cansig.c BUILDS double float fixed LIBS hk_can_map)
if(TARGET test_p_cansig)
  target_include_directories(test_p_cansig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
# no heap on the packing path (hk_heapwatch defines the allocator: not under ASan)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_cansig_noheap SOURCES test_p_cansig_noheap.c ../support/hk_heapwatch.c
    BUILDS double float fixed LIBS hk_can_map)
  if(TARGET test_p_cansig_noheap)
    target_include_directories(test_p_cansig_noheap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endif()

if(CMAKE_CROSSCOMPILING OR NOT HK_SCALAR STREQUAL "double")
  return()
endif()
set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings and cantools (tools/pyenv.sh)")
if(NOT EXISTS ${HK_PYENV}/bin/python AND NOT "$ENV{CI}" STREQUAL "true")
  message(STATUS "p_cansig: no venv at ${HK_PYENV} (bash tools/pyenv.sh): the cantools comparisons are not registered")
  return()
endif()
# the C side of the comparisons: packs and unpacks on request, and runs hilkit dbc's code; its
# layout tables are written at build time by the importer (hk_dbc_header, sig.cmake), so the
# comparison is of what the tool writes from the DBC (test_p_cansig_dbc2c: the same bytes as
# the checked-in layouts_gen.h the other builds compile)
hk_dbc_header(OUT ${CMAKE_CURRENT_BINARY_DIR}/gen/layouts_build.h DBC ${CMAKE_CURRENT_SOURCE_DIR}/layouts.dbc
  ARGS --name hk_layouts)
add_executable(cansig_xcheck cansig_xcheck.c ${PROJECT_SOURCE_DIR}/tools/hilkit/dbc.c
  ${CMAKE_CURRENT_BINARY_DIR}/gen/layouts_build.h)
target_compile_definitions(cansig_xcheck PRIVATE HK_LAYOUTS_BUILD)
target_include_directories(cansig_xcheck PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_include_directories(cansig_xcheck PRIVATE ${PROJECT_SOURCE_DIR}/tools/hilkit)
target_link_libraries(cansig_xcheck PRIVATE hk_can_map hk_models hk_kernel hk_options m)

set(run ${CMAKE_CURRENT_SOURCE_DIR}/with_pyenv.sh ${HK_PYENV})
# every layout both ways against cantools (thousands of random values per message), and
# hilkit dbc servo in cantools' strict mode with warnings captured, values round-tripped
add_test(NAME test_p_cansig_cantools COMMAND bash ${run} ${CMAKE_CURRENT_SOURCE_DIR}/cansig_xcheck.py
  $<TARGET_FILE:cansig_xcheck> ${CMAKE_CURRENT_SOURCE_DIR}/layouts.dbc ${CMAKE_CURRENT_BINARY_DIR})
# the importer: its headers are the ones compiled here; every refusal names message and signal
add_test(NAME test_p_cansig_dbc2c COMMAND bash ${run} ${CMAKE_CURRENT_SOURCE_DIR}/dbc2c_check.py
  $<TARGET_FILE:cansig_xcheck> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(test_p_cansig_cantools test_p_cansig_dbc2c PROPERTIES TIMEOUT 300)
# the same servo checks through the hilkit program itself, once its main dispatches `dbc`
file(STRINGS ${PROJECT_SOURCE_DIR}/tools/hilkit/main.c hk_dispatch REGEX "hk_cmd_dbc")
if(TARGET hilkit AND hk_dispatch)
  add_test(NAME test_p_cansig_hilkit_dbc COMMAND bash ${run} ${CMAKE_CURRENT_SOURCE_DIR}/cansig_xcheck.py
    $<TARGET_FILE:cansig_xcheck> ${CMAKE_CURRENT_SOURCE_DIR}/layouts.dbc ${CMAKE_CURRENT_BINARY_DIR}/hilkit servo)
  set_tests_properties(test_p_cansig_hilkit_dbc PROPERTIES TIMEOUT 300 ENVIRONMENT "HK_HILKIT=$<TARGET_FILE:hilkit>")
endif()
