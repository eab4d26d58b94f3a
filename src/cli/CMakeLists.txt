# iapf_sim: YAML scenario in, CSV out. The only place yaml-cpp is found: the library never uses it.

# Other engineers add files here; CONFIGURE_DEPENDS re-globs on every build.
file(GLOB IAPF_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

if(NOT IAPF_CLI_SOURCES)
  message(STATUS "iapf: no src/cli/*.cpp yet, skipping the iapf_sim target")
  return()
endif()

find_package(yaml-cpp REQUIRED)  # 0.7: imported target `yaml-cpp`

add_executable(iapf_sim ${IAPF_CLI_SOURCES})
target_link_libraries(iapf_sim PRIVATE iapf::iapf yaml-cpp)
iapf_configure_own_target(iapf_sim)
# A stable path for scripts/run.sh and the cli.* tests: <build>/iapf_sim.
set_target_properties(iapf_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

if(IAPF_INSTALL)
  install(TARGETS iapf_sim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
