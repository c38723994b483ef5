# the model test harness itself (tests/support/hk_mtest.h), exercised on the mass-spring-damper
hk_add_test(test_harness SOURCES test_harness.c BUILDS double float fixed)
hk_add_eigen_test(test_harness_eig SOURCES test_harness_eig.cpp)
