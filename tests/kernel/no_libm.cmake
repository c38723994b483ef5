# no_libm.cmake - fails if the fixed build's kernel or models reference a libm function.
# Run by CTest: cmake -DNM=... -DLIBS="a;b" -P no_libm.cmake
foreach(lib ${LIBS})
  execute_process(COMMAND ${NM} -u ${lib} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm failed on ${lib}")
  endif()
  string(REGEX MATCHALL "U (a?sinh?|a?cosh?|a?tanh?|atan2|sqrt|cbrt|exp2?|expm1|log|log2|log10|log1p|pow|hypot|floor|ceil|round|lround|trunc|fmod|remainder|fabs|fmin|fmax|fma|ldexp|frexp|modf)[fl]?\n" bad "${out}")
  if(bad)
    message(FATAL_ERROR "${lib} uses libm in the fixed build: ${bad}")
  endif()
  message(STATUS "${lib}: no libm symbol")
endforeach()
