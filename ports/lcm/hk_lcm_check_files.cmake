# cmake -DFILES=a;b;... -P hk_lcm_check_files.cmake: fail when any file is missing (lcm-gen
# 1.3.1 reports some failures, e.g. a missing output directory, with exit status 0).
foreach(f ${FILES})
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "lcm-gen did not produce ${f}")
  endif()
endforeach()
