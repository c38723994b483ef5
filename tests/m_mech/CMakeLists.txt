# catalogue §1-2 mechanical building blocks and elastic transmissions: E1 rigid_shaft, E2 gear,
# E3 rack_pinion, E7 two_mass, E8 shaft_chain, E9 two_motor_load
add_library(mech_common STATIC mech_common.c)
target_link_libraries(mech_common PUBLIC hk_testutil hk_models hk_kernel hk_options)
target_include_directories(mech_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMOCKA_INCLUDE_DIRS})

foreach(t rigid_shaft gear)
  hk_add_test(mech_${t} SOURCES test_mech_${t}.c BUILDS double float fixed LIBS mech_common)
endforeach()
