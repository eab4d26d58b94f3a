find_package(Catch2 REQUIRED)  # 2.x: Catch2::Catch2, and Catch.cmake on CMAKE_MODULE_PATH
include(Catch)

# The test programs' optimisation level, separately from everything a user runs: iapf_sim (which
# the cli.* tests drive), the benchmarks and the headers' consumers keep the build type's. -O1
# compiles the test programs in about 60 % of -O3's time (docs/performance.md, "The test
# command's time"); IEEE arithmetic without -ffast-math gives the same results at any level.
set(IAPF_TEST_OPT "" CACHE STRING
    "Optimisation flags of the unit-test programs only, e.g. -O1 (empty: the build type's)")
function(iapf_configure_test_program target)
  iapf_configure_own_target(${target})
  iapf_override_opt(${target} "${IAPF_TEST_OPT}")
endfunction()

# ---------------------------------------------------------------------------------------------
# Unit tests, laid out like the headers: tests/test_X.cpp and tests/fields/ test include/iapf/X.hpp
# and fields/ (iapf::core), tests/fcl/ and tests/sim/ the other two layers. Two executables, so
# that the core's tests link iapf::core alone (Eigen) and build wherever the core does (the ARM
# cross-build too); one ctest case per TEST_CASE. CONFIGURE_DEPENDS re-globs on every build.
file(GLOB IAPF_CORE_TEST_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/fields/test_*.cpp")
file(GLOB IAPF_SIM_TEST_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/fcl/test_*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/sim/test_*.cpp")
list(SORT IAPF_CORE_TEST_SOURCES)
list(SORT IAPF_SIM_TEST_SOURCES)

# Catch2's runner is the biggest translation unit and none of our code: compile it once, quickly
# (-O0 -g0) and without sanitizers, whatever the build type. That saves ~2 min of CPU per ASan
# build; an uninstrumented object links fine into an ASan/UBSan program.
add_library(iapf_catch_main OBJECT catch_main.cpp)
target_link_libraries(iapf_catch_main PRIVATE Catch2::Catch2)
target_compile_features(iapf_catch_main PRIVATE cxx_std_17)
if(NOT MSVC)
  target_compile_options(iapf_catch_main PRIVATE -O0 -g0)
endif()

# --warn NoTests: a ctest case whose spec matches no TEST_CASE fails instead of passing silently.
# That happens when a TEST_CASE name contains ';' (CMake's list separator: Catch2 2.x's discovery
# splits the name in two, and neither half matches). Use ',' or ' - ' in names instead.
# Each layer's test files are compiled in batches of 8 per translation unit (CMake's unity build):
# every sim test file instantiated the whole Simulator for itself, and the core's parsed the same
# headers. 124 -> 52 s of CPU for iapf_sim_tests, 56 -> 30 s for iapf_core_tests, the same 77 and
# 101 test cases (docs/performance.md, "The test command's time"). Helpers in the files'
# anonymous namespaces therefore need distinct names within a layer; -DIAPF_TEST_UNITY_BUILD=OFF
# compiles each file alone.
option(IAPF_TEST_UNITY_BUILD "Compile each layer's unit-test files in batches (unity build)" ON)
foreach(_layer core sim)
  string(TOUPPER "${_layer}" _LAYER)
  add_executable(iapf_${_layer}_tests $<TARGET_OBJECTS:iapf_catch_main>
                 ${IAPF_${_LAYER}_TEST_SOURCES})
  set_target_properties(iapf_${_layer}_tests PROPERTIES
                        UNITY_BUILD ${IAPF_TEST_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
  target_include_directories(iapf_${_layer}_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  iapf_configure_test_program(iapf_${_layer}_tests)
  target_compile_definitions(iapf_${_layer}_tests PRIVATE
    IAPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # e.g. to load scenarios/*.yaml fixtures
  catch_discover_tests(iapf_${_layer}_tests EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS ${_layer})
endforeach()
target_link_libraries(iapf_core_tests PRIVATE iapf::core Catch2::Catch2)
target_link_libraries(iapf_sim_tests PRIVATE iapf::iapf Catch2::Catch2)

# ---------------------------------------------------------------------------------------------
# The core's boundary (label "boundary"): every header of iapf::core compiles alone with Eigen only
# and reaches no FCL or threading header (tests/boundary/core_header.cmake). Needs a GCC/Clang-style
# driver. The list is the folder itself, so a new core header is covered the day it is added.
if(NOT MSVC)
  file(GLOB _iapf_core_headers CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include"
       "${PROJECT_SOURCE_DIR}/include/iapf/*.hpp" "${PROJECT_SOURCE_DIR}/include/iapf/fields/*.hpp")
  list(REMOVE_ITEM _iapf_core_headers iapf/all.hpp)  # the all-in-one of iapf::iapf
  get_target_property(_iapf_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  foreach(_h IN LISTS _iapf_core_headers)
    add_test(NAME boundary.core.${_h}
      COMMAND "${CMAKE_COMMAND}" "-DCXX=${CMAKE_CXX_COMPILER}" "-DHEADER=${_h}"
              "-DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include" "-DEIGEN_DIRS=${_iapf_eigen_dirs}"
              "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/boundary"
              -P "${CMAKE_CURRENT_SOURCE_DIR}/boundary/core_header.cmake")
    set_tests_properties(boundary.core.${_h} PROPERTIES LABELS boundary TIMEOUT 120)
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# Documentation that must stay true (label "docs"): the README's code is examples/embedding.cpp
# verbatim, which install_consumer builds against iapf::core.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.readme_snippet
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_snippet.py"
            "${PROJECT_SOURCE_DIR}")
  set_tests_properties(docs.readme_snippet PROPERTIES LABELS docs TIMEOUT 60)
  # Every shipped and test scenario against schema/scenario.schema.json, and the schema rejects
  # the invalid fixtures a schema can express (tests/schema/check_schema.py; needs Debian's
  # python3-jsonschema and python3-yaml, which scripts/install-deps.sh installs).
  # Debian's interpreter sees Debian's packages; a pyenv or venv python3 first on PATH may not.
  if(EXISTS /usr/bin/python3)
    set(_iapf_system_python /usr/bin/python3)
  else()
    set(_iapf_system_python "${Python3_EXECUTABLE}")
  endif()
  add_test(NAME schema.scenarios
    COMMAND "${_iapf_system_python}" "${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py"
            "${PROJECT_SOURCE_DIR}")
  set_tests_properties(schema.scenarios PROPERTIES LABELS schema TIMEOUT 60 SKIP_RETURN_CODE 77)
else()
  message(SEND_ERROR "iapf: the tests need python3 (docs.*, cli.*, schema.*): install python3 "
                     "or configure with -DIAPF_BUILD_TESTS=OFF")
endif()

# ---------------------------------------------------------------------------------------------
# No-allocation proof (STYLE habit 3): its own program, since EIGEN_RUNTIME_NO_MALLOC must hold in
# every translation unit and its counting operator new is global. Exit status 0 = no allocation.
# Two programs: the controller alone (iapf::core, Eigen only; tests/arm/ also cross-builds it for
# aarch64) and the simulator. Eigen's EIGEN_RUNTIME_NO_MALLOC check is an eigen_assert, i.e. gone
# under NDEBUG, and Eigen allocates with std::malloc, which the counting operator new does not
# see: assertions stay on in every build type (the sources #error under NDEBUG).
foreach(_proof no_alloc_core no_alloc)
  iapf_watch_file(_iapf_has_proof "${CMAKE_CURRENT_SOURCE_DIR}/no_alloc/${_proof}.cpp")
  if(NOT _iapf_has_proof)
    continue()
  endif()
  add_executable(iapf_${_proof} no_alloc/${_proof}.cpp)
  iapf_configure_test_program(iapf_${_proof})
  target_compile_options(iapf_${_proof} PRIVATE $<IF:$<CXX_COMPILER_ID:MSVC>,/UNDEBUG,-UNDEBUG>)
  add_test(NAME ${_proof} COMMAND iapf_${_proof})
  set_tests_properties(${_proof} PROPERTIES TIMEOUT 300)
endforeach()
if(TARGET iapf_no_alloc_core)
  target_link_libraries(iapf_no_alloc_core PRIVATE iapf::core)
  set_tests_properties(no_alloc_core PROPERTIES LABELS core)
endif()
if(TARGET iapf_no_alloc)
  target_link_libraries(iapf_no_alloc PRIVATE iapf::iapf)
endif()

# ---------------------------------------------------------------------------------------------
# CLI tests (cli.*), written by the CLI engineers in tests/cli_tests.cmake. They can use
# `COMMAND iapf_sim ...` in add_test(): ctest substitutes the built binary.
iapf_watch_file(_iapf_has_cli_tests "${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake")
if(_iapf_has_cli_tests)
  if(TARGET iapf_sim)
    include("${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake")
  else()
    message(STATUS "iapf: tests/cli_tests.cmake skipped (no iapf_sim target: IAPF_BUILD_CLI is "
                   "${IAPF_BUILD_CLI}, or src/cli has no sources yet)")
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# Install + consumer test: install the just-built tree into a fresh prefix inside the build dir,
# then configure/build/run tests/consumer against it with find_package(iapf CONFIG REQUIRED).
# The consumer builds IAPF_CONSUMER_EXAMPLE_SOURCE (examples/embedding.cpp by default); the test
# exists only once that file does.
set(IAPF_CONSUMER_EXAMPLE_SOURCE "${PROJECT_SOURCE_DIR}/examples/embedding.cpp" CACHE FILEPATH
    "Source file the install/consumer test compiles against the installed package")

if(NOT IAPF_INSTALL)
  message(STATUS "iapf: IAPF_INSTALL is OFF, no install/consumer test")
else()

set(_iapf_install_test_dir "${CMAKE_CURRENT_BINARY_DIR}/install-test")
set(_iapf_install_prefix "${_iapf_install_test_dir}/prefix")
set(_iapf_consumer_build "${_iapf_install_test_dir}/consumer-build")

file(WRITE "${_iapf_install_test_dir}/install_tree.cmake" [=[
# Generated by tests/CMakeLists.txt: install BUILD_DIR into an emptied PREFIX.
file(REMOVE_RECURSE "${PREFIX}")
set(_config_args)
if(CONFIG)
  set(_config_args --config "${CONFIG}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
                        ${_config_args}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed: ${rc}")
endif()
foreach(f include/iapf/version.hpp "${CMAKEDIR}/iapfConfig.cmake"
          "${CMAKEDIR}/iapfConfigVersion.cmake" "${CMAKEDIR}/iapfCoreTargets.cmake"
          "${CMAKEDIR}/iapfFclTargets.cmake" "${CMAKEDIR}/iapfSimTargets.cmake")
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "install tree lacks ${f}")
  endif()
endforeach()
]=])

file(WRITE "${_iapf_install_test_dir}/consumer.cmake" [=[
# Generated by tests/CMakeLists.txt: configure, build and run tests/consumer against PREFIX.
file(REMOVE_RECURSE "${BIN}")
set(_args -S "${SRC}" -B "${BIN}" -G "${GENERATOR}"
          "-DCMAKE_PREFIX_PATH=${PREFIX}"
          "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"
          "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
          "-DIAPF_EXAMPLE_SOURCE=${EXAMPLE}"
          "-DIAPF_EXPECTED_VERSION=${VERSION}"
          "-DIAPF_EXPECTED_PREFIX=${PREFIX}")
if(MAKE_PROGRAM)
  list(APPEND _args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(CONFIG)
  list(APPEND _args "-DCMAKE_BUILD_TYPE=${CONFIG}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" ${_args} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer against ${PREFIX} failed")
endif()
set(_build_args --build "${BIN}")
if(CONFIG)
  list(APPEND _build_args --config "${CONFIG}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" ${_build_args} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND "${BIN}/iapf_consumer" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer program exited with ${rc}")
endif()
]=])

add_test(NAME install_tree
  COMMAND "${CMAKE_COMMAND}"
          "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
          "-DPREFIX=${_iapf_install_prefix}"
          "-DCMAKEDIR=${IAPF_INSTALL_CMAKEDIR}"
          "-DCONFIG=$<CONFIG>"
          -P "${_iapf_install_test_dir}/install_tree.cmake")
set_tests_properties(install_tree PROPERTIES FIXTURES_SETUP iapf_install_tree)

iapf_watch_file(_iapf_has_example "${IAPF_CONSUMER_EXAMPLE_SOURCE}")
if(_iapf_has_example)
  add_test(NAME install_consumer
    COMMAND "${CMAKE_COMMAND}"
            "-DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
            "-DBIN=${_iapf_consumer_build}"
            "-DPREFIX=${_iapf_install_prefix}"
            "-DGENERATOR=${CMAKE_GENERATOR}"
            "-DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
            "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
            "-DEXAMPLE=${IAPF_CONSUMER_EXAMPLE_SOURCE}"
            "-DVERSION=${PROJECT_VERSION}"
            "-DCONFIG=$<CONFIG>"
            -P "${_iapf_install_test_dir}/consumer.cmake")
  set_tests_properties(install_consumer PROPERTIES
    FIXTURES_REQUIRED iapf_install_tree
    TIMEOUT 600)
else()
  message(STATUS "iapf: ${IAPF_CONSUMER_EXAMPLE_SOURCE} does not exist yet, "
                 "no install_consumer test (install_tree still runs)")
endif()

endif()  # IAPF_INSTALL

# Further test groups, one file each (python tools, property tests, ...): tests/cmake/*.cmake.
file(GLOB _iapf_test_groups CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmake/*.cmake")
list(SORT _iapf_test_groups)
foreach(_group IN LISTS _iapf_test_groups)
  include("${_group}")
endforeach()
