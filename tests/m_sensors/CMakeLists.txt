# sensors and drives of the motor test bench (models/sensors, models/drives) and hilkit describe
add_library(sens_common STATIC sens_common.c)
target_link_libraries(sens_common PUBLIC hk_testutil)

hk_add_test(test_sens_encoder SOURCES test_encoder.c BUILDS double float fixed LIBS sens_common)
hk_add_test(test_sens_noise SOURCES test_noise.c BUILDS double float fixed LIBS sens_common)
hk_add_test(test_sens_hbridge SOURCES test_hbridge.c BUILDS double float fixed LIBS sens_common)
