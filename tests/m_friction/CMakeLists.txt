# friction models of seed ch. 5 (catalogue §6): F1, F3, F4, F6, F7
add_library(fric_testutil STATIC fric_test.c)
target_link_libraries(fric_testutil PUBLIC hk_testutil hk_models hk_kernel hk_options)
hk_add_test(test_fric_map SOURCES test_fric_map.c BUILDS double float fixed)
hk_add_test(test_fric_dahl SOURCES test_fric_dahl.c BUILDS double float fixed LIBS fric_testutil)
hk_add_test(test_fric_lugre SOURCES test_fric_lugre.c BUILDS double float fixed LIBS fric_testutil)
hk_add_test(test_fric_karnopp SOURCES test_fric_karnopp.c BUILDS double float fixed LIBS fric_testutil)
hk_add_test(test_fric_ep SOURCES test_fric_ep.c BUILDS double float fixed LIBS fric_testutil)
hk_add_eigen_test(test_fric_eig SOURCES test_fric_eig.cpp)
