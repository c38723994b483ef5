# the model library as a whole: the registry (models.def) and the class self-checks
hk_add_test(test_registry SOURCES test_registry.c BUILDS double float fixed)
# every class a header declares (HK_MODEL_DECLARE) is in models.def, and every line of models.def
# names a declared class
add_test(NAME test_registry_declared COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/models
  -P ${CMAKE_CURRENT_SOURCE_DIR}/registry_declared.cmake)
# docs/models.md is generated from the code (tools/docs/models_md.py): fail when it is stale
find_program(HK_PYTHON3 python3)
if(HK_SCALAR STREQUAL "double" AND NOT CMAKE_CROSSCOMPILING AND HK_PYTHON3 AND TARGET hilkit)
  add_test(NAME test_docs_models COMMAND ${HK_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/docs/models_md.py
    --hilkit $<TARGET_FILE:hilkit> --src ${PROJECT_SOURCE_DIR} --check ${PROJECT_SOURCE_DIR}/docs/models.md)
endif()
