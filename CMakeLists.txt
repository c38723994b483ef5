# hilkit: a fixed-step, allocation-free C simulation kernel for embedded targets.
cmake_minimum_required(VERSION 3.20)
# C only for now: C++17 is allowed in tools/ and tests/ (enable_language(CXX) there when used)
project(hilkit VERSION 0.1.0 LANGUAGES C)

set(HK_SCALAR "double" CACHE STRING "scalar build: double, float or fixed")
set_property(CACHE HK_SCALAR PROPERTY STRINGS double float fixed)
set(HK_FIX_FRAC 16 CACHE STRING "fraction bits of the fixed-point scalar (8..28)")
option(HK_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HK_BUILD_TESTS "build the CMocka tests" ON)
option(HK_BUILD_TOOLS "build the desktop tools (hilkit, bench)" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

include(cmake/hk_options.cmake)

# host double builds: C++17 and Eigen 3 for the tests that check linearisations against Eigen
# (tools/deps.sh installs libeigen3-dev); never on the embedded path
if(HK_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING AND HK_SCALAR STREQUAL "double")
  enable_language(CXX)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  set(HK_HAVE_EIGEN ON)
endif()

enable_testing()

add_subdirectory(kernel)
add_subdirectory(models)
add_subdirectory(ports/posix) # the POSIX executive (returns at once on bare-metal targets)
add_subdirectory(ports/lcm) # LCM message types (host builds only: returns at once when cross)
add_subdirectory(ports/socketcan) # SocketCAN port (Linux builds only)
if(HK_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(HK_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# firmware for the target cost report (tools/bench/fw/target_report.sh); the port's library
# hk_baremetal is defined with the tests (its own tests need CMocka)
if(HK_TARGET MATCHES "^cortex-" AND TARGET hk_baremetal)
  add_subdirectory(tools/bench/fw)
endif()
