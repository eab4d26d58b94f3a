# The core on a foreign architecture: a standalone project that builds iapf::core's unit tests
# (tests/test_*.cpp, tests/fields/test_*.cpp) and the controller's no-allocation proof
# (tests/no_alloc/no_alloc_core.cpp) with a cross toolchain, e.g.
#   cmake -S tests/arm -B build-aarch64 -DIAPF_SOURCE_DIR=$PWD \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
#   cmake --build build-aarch64 -j1 && ctest --test-dir build-aarch64 --output-on-failure
# (scripts/test-arm.sh aarch64). ctest runs them through CMAKE_CROSSCOMPILING_EMULATOR (qemu).
#
# The include path is the proof of the core's boundary: IAPF_SOURCE_DIR/include, Eigen's directory
# and a private directory holding only catch2/ — never the host's /usr/include, so FCL, yaml-cpp
# and the simulator's dependencies cannot be found even by accident.
cmake_minimum_required(VERSION 3.16...3.25)
project(iapf_arm LANGUAGES CXX)
enable_testing()

set(IAPF_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "The iapf source tree")
get_filename_component(IAPF_SOURCE_DIR "${IAPF_SOURCE_DIR}" ABSOLUTE)
set(IAPF_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Directory holding Eigen/Core")
set(IAPF_CATCH2_HEADER /usr/include/catch2/catch.hpp CACHE FILEPATH "Catch2 2.x single header")
set(IAPF_ARM_TEST_ARGS "" CACHE STRING
    "Extra arguments of the Catch2 runner (a ;-list), e.g. a test spec for a quicker run")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # as scripts/test.sh's host build
endif()
foreach(_f "${IAPF_SOURCE_DIR}/include/iapf/iapf.hpp" "${IAPF_EIGEN_INCLUDE_DIR}/Eigen/Core"
           "${IAPF_CATCH2_HEADER}")
  if(NOT EXISTS "${_f}")
    message(FATAL_ERROR "iapf_arm: ${_f} not found (IAPF_SOURCE_DIR, IAPF_EIGEN_INCLUDE_DIR, "
                        "IAPF_CATCH2_HEADER)")
  endif()
endforeach()
if(IAPF_EIGEN_INCLUDE_DIR STREQUAL "/usr/include" OR IAPF_EIGEN_INCLUDE_DIR STREQUAL "/usr/include/")
  message(FATAL_ERROR "iapf_arm: IAPF_EIGEN_INCLUDE_DIR must not be /usr/include itself")
endif()

# A directory that holds nothing but catch2/catch.hpp.
set(_catch_dir "${CMAKE_CURRENT_BINARY_DIR}/catch2-only")
file(MAKE_DIRECTORY "${_catch_dir}/catch2")
configure_file("${IAPF_CATCH2_HEADER}" "${_catch_dir}/catch2/catch.hpp" COPYONLY)

# iapf::core as the cross build sees it: the include directory and Eigen, nothing else.
add_library(iapf_core_arm INTERFACE)
target_include_directories(iapf_core_arm INTERFACE "${IAPF_SOURCE_DIR}/include")
target_include_directories(iapf_core_arm SYSTEM INTERFACE "${IAPF_EIGEN_INCLUDE_DIR}")
target_compile_features(iapf_core_arm INTERFACE cxx_std_17)

set(_warnings -Wall -Wextra -Wpedantic -Werror)

# The unit tests of the core: the same glob as tests/CMakeLists.txt's iapf_core_tests.
file(GLOB _core_tests CONFIGURE_DEPENDS "${IAPF_SOURCE_DIR}/tests/test_*.cpp"
     "${IAPF_SOURCE_DIR}/tests/fields/test_*.cpp")
list(SORT _core_tests)
if(NOT _core_tests)
  message(FATAL_ERROR "iapf_arm: no tests/test_*.cpp in ${IAPF_SOURCE_DIR}")
endif()
# Catch2's runner: the biggest translation unit and none of our code; -O0 as on the host.
add_library(iapf_arm_catch_main OBJECT "${IAPF_SOURCE_DIR}/tests/catch_main.cpp")
target_include_directories(iapf_arm_catch_main SYSTEM PRIVATE "${_catch_dir}")
target_compile_features(iapf_arm_catch_main PRIVATE cxx_std_17)
target_compile_options(iapf_arm_catch_main PRIVATE -O0 -g0)

add_executable(iapf_core_tests $<TARGET_OBJECTS:iapf_arm_catch_main> ${_core_tests})
target_link_libraries(iapf_core_tests PRIVATE iapf_core_arm)
target_include_directories(iapf_core_tests PRIVATE "${IAPF_SOURCE_DIR}/tests")
target_include_directories(iapf_core_tests SYSTEM PRIVATE "${_catch_dir}")
target_compile_definitions(iapf_core_tests PRIVATE IAPF_SOURCE_DIR="${IAPF_SOURCE_DIR}")
# -Wno-psabi: GCC's note that std::pair<double, double> is passed differently since GCC 10.1 (an
# ABI change of the platform's, irrelevant to a test program built by one compiler).
target_compile_options(iapf_core_tests PRIVATE ${_warnings} -Wno-psabi)
# In batches of 8 files per translation unit, as the host's iapf_core_tests (tests/CMakeLists.txt):
# 12 translation units at -O3 took 293 s on one core, 2 batches 94 s on two.
set_target_properties(iapf_core_tests PROPERTIES CXX_EXTENSIONS OFF
                      UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# Two ctest cases, not one per TEST_CASE (Catch2's discovery would start qemu for each), so that
# ctest -j2 runs them side by side: under qemu the obstacle geometry's dense sweeps take ~65 s,
# everything else ~35 s. "[obstacles]" and "~[obstacles]" together select every test case.
add_test(NAME core_tests.obstacles
         COMMAND iapf_core_tests --warn NoTests "[obstacles]" ${IAPF_ARM_TEST_ARGS})
add_test(NAME core_tests.others
         COMMAND iapf_core_tests --warn NoTests "~[obstacles]" ${IAPF_ARM_TEST_ARGS})
set_tests_properties(core_tests.obstacles core_tests.others PROPERTIES TIMEOUT 600)

# The controller's no-allocation proof, assertions on (Eigen's malloc check is an eigen_assert).
add_executable(iapf_no_alloc_core "${IAPF_SOURCE_DIR}/tests/no_alloc/no_alloc_core.cpp")
target_link_libraries(iapf_no_alloc_core PRIVATE iapf_core_arm)
target_compile_options(iapf_no_alloc_core PRIVATE ${_warnings} -UNDEBUG)
set_target_properties(iapf_no_alloc_core PROPERTIES CXX_EXTENSIONS OFF)
add_test(NAME no_alloc_core COMMAND iapf_no_alloc_core)
set_tests_properties(no_alloc_core PROPERTIES TIMEOUT 600)
