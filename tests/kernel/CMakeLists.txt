# kernel tests (shared file: each engineer adds own lines)
hk_add_test(test_fixed SOURCES test_fixed.c BUILDS fixed)
hk_add_test(test_math SOURCES test_math.c BUILDS double float fixed)
