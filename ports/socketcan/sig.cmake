# Signal packing (hk_can_sig: pure C, no operating system, no libm; every target and scalar
# build) and a plant's CAN mapping with its DBC writer (hk_can_map: kernel systems and stdio).
# Included by ports/socketcan/CMakeLists.txt and, on targets where that file stops early (bare
# metal, no linux/can headers), by tests/p_cansig/CMakeLists.txt; the guard makes it once.
# hk_dbc_header(OUT header DBC file.dbc [PLANT signals.json] [ARGS ...]) runs the DBC importer
# tools/dbc/hk_dbc2c.py at build time with the cantools venv of tools/pyenv.sh (HK_PYENV, made
# first when missing); signals.json is `hilkit dbc PLANT --json`.
if(TARGET hk_can_sig)
  return()
endif()
add_library(hk_can_sig STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_can_sig.c)
target_include_directories(hk_can_sig PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(hk_can_sig PUBLIC hk_kernel hk_options) # hk_status.h, hk_msgf

add_library(hk_can_map STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_can_map.c)
target_link_libraries(hk_can_map PUBLIC hk_can_sig hk_kernel hk_options)

set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings and cantools (tools/pyenv.sh)")
set(HK_DBC2C ${CMAKE_CURRENT_LIST_DIR}/../../tools/dbc/hk_dbc2c.py CACHE INTERNAL "")
function(hk_dbc_header)
  cmake_parse_arguments(D "" "OUT;DBC;PLANT" "ARGS" ${ARGN})
  set(plant "")
  if(D_PLANT)
    set(plant --plant ${D_PLANT})
  endif()
  get_filename_component(dir ${D_OUT} DIRECTORY)
  add_custom_command(OUTPUT ${D_OUT}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tools/pyenv.sh ${HK_PYENV} > /dev/null
    COMMAND ${HK_PYENV}/bin/python ${HK_DBC2C} ${D_DBC} ${plant} --out ${D_OUT} ${D_ARGS}
    DEPENDS ${D_DBC} ${D_PLANT} ${HK_DBC2C}
    COMMENT "hk_dbc2c: ${D_DBC} -> ${D_OUT}" VERBATIM)
endfunction()
