# A downstream project, as a user would write it, built by the install_consumer ctest case against
# a fresh install prefix. Standalone use:
#   cmake -S tests/consumer -B /tmp/c -DCMAKE_PREFIX_PATH=<prefix> -DIAPF_EXAMPLE_SOURCE=<file.cpp>
cmake_minimum_required(VERSION 3.16...3.25)
project(iapf_consumer LANGUAGES CXX)

if(NOT IAPF_EXAMPLE_SOURCE OR NOT EXISTS "${IAPF_EXAMPLE_SOURCE}")
  message(FATAL_ERROR "pass -DIAPF_EXAMPLE_SOURCE=<existing .cpp> (got '${IAPF_EXAMPLE_SOURCE}')")
endif()

# Flight software asks for the core alone: Eigen, never FCL or threads.
find_package(iapf ${IAPF_EXPECTED_VERSION} CONFIG REQUIRED COMPONENTS core)
if(TARGET iapf::fcl OR TARGET iapf::sim OR TARGET fcl)
  message(FATAL_ERROR "find_package(iapf COMPONENTS core) defined FCL or simulator targets")
endif()

# The package must be the one under test, not some other installed copy.
if(IAPF_EXPECTED_PREFIX)
  get_filename_component(_found "${iapf_DIR}" REALPATH)
  get_filename_component(_want "${IAPF_EXPECTED_PREFIX}" REALPATH)
  string(FIND "${_found}/" "${_want}/" _pos)
  if(NOT _pos EQUAL 0)
    message(FATAL_ERROR "found iapf in ${iapf_DIR}, expected under ${IAPF_EXPECTED_PREFIX}")
  endif()
endif()
if(IAPF_EXPECTED_VERSION AND NOT iapf_VERSION VERSION_EQUAL IAPF_EXPECTED_VERSION)
  message(FATAL_ERROR "iapf_VERSION is ${iapf_VERSION}, expected ${IAPF_EXPECTED_VERSION}")
endif()

# iapf::core must not push flags onto its users, and it links Eigen and nothing else.
foreach(_prop INTERFACE_COMPILE_OPTIONS INTERFACE_COMPILE_DEFINITIONS INTERFACE_LINK_OPTIONS)
  get_target_property(_val iapf::core ${_prop})
  if(_val)
    message(FATAL_ERROR "iapf::core sets ${_prop} = '${_val}' on its consumers")
  endif()
endforeach()
get_target_property(_libs iapf::core INTERFACE_LINK_LIBRARIES)
if(NOT _libs STREQUAL "Eigen3::Eigen")
  message(FATAL_ERROR "iapf::core links '${_libs}': the core must need Eigen3::Eigen only")
endif()

# The whole package (no components) brings the other layers, with FCL and threads.
find_package(iapf ${IAPF_EXPECTED_VERSION} CONFIG REQUIRED)
foreach(_t iapf::fcl iapf::sim iapf::iapf)
  if(NOT TARGET ${_t})
    message(FATAL_ERROR "find_package(iapf) without components did not define ${_t}")
  endif()
endforeach()
get_target_property(_libs iapf::iapf INTERFACE_LINK_LIBRARIES)
if(_libs MATCHES "yaml")
  message(FATAL_ERROR "iapf::iapf links '${_libs}': the library must not depend on yaml-cpp")
endif()

# No CMAKE_CXX_STANDARD here on purpose: C++17 must come from iapf::core's compile features.
add_executable(iapf_consumer "${IAPF_EXAMPLE_SOURCE}")
target_link_libraries(iapf_consumer PRIVATE iapf::core)
# Same path for every generator (the genex stops multi-config generators adding a <Config>/ level).
set_target_properties(iapf_consumer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<1:${CMAKE_BINARY_DIR}>")
message(STATUS "iapf_consumer: iapf ${iapf_VERSION} from ${iapf_DIR}, source ${IAPF_EXAMPLE_SOURCE}")
