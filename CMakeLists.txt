cmake_minimum_required(VERSION 3.16...3.25)

# The version lives in include/iapf/version.hpp only; parse it before project().
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/iapf/version.hpp" _iapf_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  if(NOT _iapf_version_hpp MATCHES "#define IAPF_VERSION_${_part} ([0-9]+)")
    message(FATAL_ERROR "iapf: IAPF_VERSION_${_part} not found in include/iapf/version.hpp")
  endif()
  set(_iapf_version_${_part} "${CMAKE_MATCH_1}")
endforeach()
set(_iapf_version "${_iapf_version_MAJOR}.${_iapf_version_MINOR}.${_iapf_version_PATCH}")
if(NOT _iapf_version_hpp MATCHES "#define IAPF_VERSION_STRING \"${_iapf_version}\"")
  message(FATAL_ERROR "iapf: IAPF_VERSION_STRING in include/iapf/version.hpp does not read "
                      "\"${_iapf_version}\" (the MAJOR/MINOR/PATCH macros)")
endif()

project(iapf
  VERSION ${_iapf_version}
  DESCRIPTION "Header-only improved artificial potential field formation control for multi-UAV"
  LANGUAGES CXX)

# PROJECT_IS_TOP_LEVEL needs CMake 3.21; compute it so add_subdirectory() users on 3.16 work too.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(IAPF_IS_TOP_LEVEL ON)
else()
  set(IAPF_IS_TOP_LEVEL OFF)
endif()

option(IAPF_INSTALL "Generate the install rules (headers, CMake package, iapf_sim)" ${IAPF_IS_TOP_LEVEL})
option(IAPF_BUILD_TESTS "Build the unit tests and the install/consumer test" ${IAPF_IS_TOP_LEVEL})
option(IAPF_BUILD_CLI "Build the iapf_sim command-line simulator (needs yaml-cpp)" ${IAPF_IS_TOP_LEVEL})
option(IAPF_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(IAPF_BUILD_PYTHON "Build the Python module iapf (needs yaml-cpp, Python and nanobind)" OFF)
option(IAPF_SANITIZE "Build our own targets (tests, CLI, bench) with ASan + UBSan" OFF)
option(IAPF_WERROR "Treat warnings as errors on our own targets (never on the iapf:: targets)" ON)
set(IAPF_INSTALL_CMAKEDIR "lib/cmake/iapf" CACHE STRING
    "Where iapfConfig.cmake is installed, relative to the install prefix")

if(IAPF_IS_TOP_LEVEL)
  get_property(_iapf_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
  if(NOT _iapf_multi_config AND NOT CMAKE_BUILD_TYPE)
    message(STATUS "iapf: no CMAKE_BUILD_TYPE given, using Release")
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
  endif()
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)  # target `fcl` (no namespace); brings ccd (and octomap) itself
find_package(Threads REQUIRED)  # the Simulator's thread pool (sim/thread_pool.hpp)

# ---------------------------------------------------------------------------------------------
# The library: header-only, so everything here is a usage requirement of consumers. Only what a
# consumer truly needs goes on it: include path, C++17 and the dependencies of its layer. No
# warnings, no -O, no sanitizers, no definitions. Three layers, as the header folders show:
#   iapf::core  include/iapf/*.hpp, fields/  Eigen only (what an autopilot links)
#   iapf::fcl   include/iapf/fcl/            + FCL: the FCL distance backend
#   iapf::sim   include/iapf/sim/            + Threads: scenario, simulator, broadphase, metrics
#   iapf::iapf  all of them (include/iapf/all.hpp)
# Every target exposes the one include/ directory; which headers a user may include is what the
# target promises (tests/boundary checks that core headers need neither FCL nor threads).
add_library(iapf_core INTERFACE)
add_library(iapf::core ALIAS iapf_core)
set_target_properties(iapf_core PROPERTIES EXPORT_NAME core)
target_include_directories(iapf_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(iapf_core INTERFACE cxx_std_17)
target_link_libraries(iapf_core INTERFACE Eigen3::Eigen)

add_library(iapf_fcl INTERFACE)
add_library(iapf::fcl ALIAS iapf_fcl)
set_target_properties(iapf_fcl PROPERTIES EXPORT_NAME fcl)
target_link_libraries(iapf_fcl INTERFACE iapf_core fcl)

add_library(iapf_simulation INTERFACE)
add_library(iapf::sim ALIAS iapf_simulation)
set_target_properties(iapf_simulation PROPERTIES EXPORT_NAME sim)
target_link_libraries(iapf_simulation INTERFACE iapf_fcl Threads::Threads)

add_library(iapf INTERFACE)
add_library(iapf::iapf ALIAS iapf)
target_link_libraries(iapf INTERFACE iapf_simulation)

# ---------------------------------------------------------------------------------------------
# Flags for the targets we build ourselves (tests, CLI, bench). Call on each such target.
# Optimisation flags of one of our targets on top of the build type's (IAPF_TEST_OPT for the test
# programs, IAPF_BENCH_OPT for the benchmarks); empty: none.
function(iapf_override_opt target flags)
  if(flags)
    separate_arguments(_opt UNIX_COMMAND "${flags}")
    target_compile_options(${target} PRIVATE ${_opt})
  endif()
endfunction()

function(iapf_configure_own_target target)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 /permissive- $<$<BOOL:${IAPF_WERROR}>:/WX>)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                                             $<$<BOOL:${IAPF_WERROR}>:-Werror>)
    # GCC 12 at -O2 reports -Wmaybe-uninitialized inside FCL's own templates once they are
    # inlined into our code (e.g. fcl::distance<float> -> halfspace-inl.h p_CV_deepest through
    # Eigen's SSE packets); system-header suppression does not cover inlined middle-end
    # warnings. Keep the warning visible but do not fail the build on it.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-error=maybe-uninitialized)
    endif()
  endif()
  if(IAPF_SANITIZE)
    if(MSVC)
      message(FATAL_ERROR "iapf: IAPF_SANITIZE is only implemented for GCC/Clang")
    endif()
    set(_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_compile_options(${target} PRIVATE ${_san})  # debug info: from the build type
    target_link_options(${target} PRIVATE ${_san})
  endif()
endfunction()

# ---------------------------------------------------------------------------------------------
# A file whose later appearance must re-run the configure step on the next build: a glob with
# CONFIGURE_DEPENDS on the exact path does that. Sets <out_var> to TRUE when it exists.
function(iapf_watch_file out_var path)
  file(GLOB _found CONFIGURE_DEPENDS "${path}")
  if(_found)
    set(${out_var} TRUE PARENT_SCOPE)
  else()
    set(${out_var} FALSE PARENT_SCOPE)
  endif()
endfunction()

if(IAPF_BUILD_CLI OR IAPF_BUILD_PYTHON)
  add_subdirectory(src/cli)  # iapf_cli_io (the loader, shared with Python) and iapf_sim
endif()
if(IAPF_BUILD_PYTHON AND IAPF_SANITIZE)
  message(STATUS "iapf: no Python module in a sanitizer build (python3 cannot load an ASan module)")
elseif(IAPF_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(IAPF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(IAPF_BUILD_BENCH)
  iapf_watch_file(_iapf_has_bench "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  if(_iapf_has_bench)
    add_subdirectory(bench)
  else()
    message(STATUS "iapf: IAPF_BUILD_BENCH is ON but bench/CMakeLists.txt does not exist yet")
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# Install: headers + exported target + config/version files (consumers: find_package(iapf)).
if(IAPF_INSTALL)
  include(CMakePackageConfigHelpers)

  install(TARGETS iapf_core EXPORT iapfCoreTargets)
  install(TARGETS iapf_fcl EXPORT iapfFclTargets)
  install(TARGETS iapf_simulation iapf EXPORT iapfSimTargets)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/iapf"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.hxx" PATTERN "*.ipp")
  foreach(_set Core Fcl Sim)
    install(EXPORT iapf${_set}Targets
            NAMESPACE iapf::
            FILE iapf${_set}Targets.cmake
            DESTINATION "${IAPF_INSTALL_CMAKEDIR}")
  endforeach()

  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/iapfConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/iapfConfig.cmake"
    INSTALL_DESTINATION "${IAPF_INSTALL_CMAKEDIR}")
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/iapfConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
  # pkg-config, for builds without CMake: iapf-core (Eigen only) and iapf (with FCL). Header-only,
  # so they go to share/pkgconfig, as eigen3.pc does.
  foreach(_pc iapf-core iapf)
    configure_file("${PROJECT_SOURCE_DIR}/cmake/${_pc}.pc.in" "${PROJECT_BINARY_DIR}/${_pc}.pc" @ONLY)
    install(FILES "${PROJECT_BINARY_DIR}/${_pc}.pc" DESTINATION "${CMAKE_INSTALL_DATADIR}/pkgconfig")
  endforeach()
  install(FILES "${PROJECT_BINARY_DIR}/iapfConfig.cmake"
                "${PROJECT_BINARY_DIR}/iapfConfigVersion.cmake"
          DESTINATION "${IAPF_INSTALL_CMAKEDIR}")
endif()

if(IAPF_IS_TOP_LEVEL)
  message(STATUS "iapf ${PROJECT_VERSION}: build type '${CMAKE_BUILD_TYPE}', tests ${IAPF_BUILD_TESTS}, "
                 "cli ${IAPF_BUILD_CLI}, python ${IAPF_BUILD_PYTHON}, "
                 "bench ${IAPF_BUILD_BENCH}, sanitize ${IAPF_SANITIZE}, "
                 "werror ${IAPF_WERROR}, install ${IAPF_INSTALL}")
endif()
