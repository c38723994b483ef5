# the model library as a whole: the registry (models.def) and the class self-checks
hk_add_test(test_registry SOURCES test_registry.c BUILDS double float fixed)
# every class a header declares (HK_MODEL_DECLARE) is in models.def, and every line of models.def
# names a declared class
add_test(NAME test_registry_declared COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/models
  -P ${CMAKE_CURRENT_SOURCE_DIR}/registry_declared.cmake)
