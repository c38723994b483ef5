hk_add_test(test_system SOURCES test_system.c test_models.c BUILDS double float fixed)
hk_add_test(test_servo4 SOURCES test_servo4.c BUILDS double float fixed)
