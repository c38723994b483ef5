# sensors and drives of the motor test bench (models/sensors, models/drives) and hilkit describe
add_library(sens_common STATIC sens_common.c)
target_link_libraries(sens_common PUBLIC hk_testutil)

hk_add_test(test_sens_encoder SOURCES test_encoder.c BUILDS double float fixed LIBS sens_common)
hk_add_test(test_sens_noise SOURCES test_noise.c BUILDS double float fixed LIBS sens_common)
hk_add_test(test_sens_hbridge SOURCES test_hbridge.c BUILDS double float fixed LIBS sens_common)

# hilkit describe names every state, input, output and parameter (host builds with the tool)
if(TARGET hilkit AND NOT CMAKE_CROSSCOMPILING)
  add_executable(sens_describe_names describe_names.c)
  target_link_libraries(sens_describe_names PRIVATE hk_models hk_kernel hk_options)
  set(sens_expect_msd "states:msd.x;states:msd.v;inputs:msd.F;outputs:msd.x;outputs:msd.v;parameters:msd.m;parameters:msd.k;parameters:msd.c")
  set(sens_expect_servo4 "states:motor.i_a;states:motor.w_m;inputs:motor.u_a;inputs:motor.T_L;inputs:shaft.w_a;inputs:shaft.w_b;outputs:motor.i_a;outputs:shaft.T;outputs:load.w;parameters:motor.R_a;parameters:motor.L_a;parameters:shaft.K_s;parameters:load.J")
  set(sens_expect_servo "states:motor.theta_m;states:friction.z;states:load.theta;inputs:friction.w;inputs:encoder.theta;outputs:encoder.w_q;outputs:friction.T;parameters:friction.sigma_0;parameters:encoder.CPR;parameters:gear.n")
  set(sens_expect_induction_drive "states:motor.i_a;states:motor.lambda_b;states:load.w;states:supply.phi;inputs:motor.w_m;inputs:load.T_a;outputs:motor.T;outputs:load.T_f;parameters:motor.M;parameters:load.F_c")
  foreach(plant servo induction_drive servo4 msd)
    add_test(NAME test_sens_describe_${plant} COMMAND ${CMAKE_COMMAND} -DHILKIT=$<TARGET_FILE:hilkit>
      -DNAMES=$<TARGET_FILE:sens_describe_names> -DPLANT=${plant} "-DEXPECT=${sens_expect_${plant}}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/describe_check.cmake)
  endforeach()
endif()
