# iapf_sim: YAML scenario in, CSV out. The only place yaml-cpp is found: the library never uses it.
#
# Two targets: iapf_cli_io, a static library with everything but main.cpp (the YAML loader and
# its diagnostics, the recorder and the tables' rows, summary.json), and iapf_sim, main.cpp on
# top of it. The Python module (python/CMakeLists.txt) links the same library, so both read a
# scenario, report its problems and lay out a run's tables with one piece of code.

# Other engineers add files here; CONFIGURE_DEPENDS re-globs on every build.
file(GLOB IAPF_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM IAPF_CLI_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")

if(NOT IAPF_CLI_SOURCES OR NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
  message(STATUS "iapf: no src/cli/*.cpp yet, skipping the iapf_sim target")
  return()
endif()

find_package(yaml-cpp REQUIRED)  # 0.7: imported target `yaml-cpp`

add_library(iapf_cli_io STATIC ${IAPF_CLI_SOURCES})
target_include_directories(iapf_cli_io PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(iapf_cli_io PUBLIC iapf::iapf yaml-cpp)
# Position-independent: it is linked into the Python extension module as well.
set_target_properties(iapf_cli_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
iapf_configure_own_target(iapf_cli_io)

if(IAPF_BUILD_CLI)
  add_executable(iapf_sim main.cpp)
  target_link_libraries(iapf_sim PRIVATE iapf_cli_io)
  iapf_configure_own_target(iapf_sim)
  # A stable path for scripts/run.sh and the cli.* tests: <build>/iapf_sim.
  set_target_properties(iapf_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

  if(IAPF_INSTALL)
    install(TARGETS iapf_sim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  endif()
endif()
