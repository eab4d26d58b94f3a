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
# Visible in python/ too, which links it (iapf_cli_io carries only its headers, below).
set_target_properties(yaml-cpp PROPERTIES IMPORTED_GLOBAL TRUE)

add_library(iapf_cli_io STATIC ${IAPF_CLI_SOURCES})
target_include_directories(iapf_cli_io PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# yaml-cpp's headers only: each program links the library itself, iapf_sim its static archive
# (below), the Python module the shared one.
target_include_directories(iapf_cli_io SYSTEM PUBLIC
                           "$<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>")
target_link_libraries(iapf_cli_io PUBLIC iapf::iapf ${CMAKE_DL_LIBS})
# Where an installed iapf_sim finds its FCL backend module (fcl_backend.cpp): <libdir>/iapf,
# relative to <bindir>.
file(RELATIVE_PATH IAPF_FCL_MODULE_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}/iapf")
target_compile_definitions(iapf_cli_io PRIVATE
                           "IAPF_FCL_MODULE_FROM_BINDIR=\"${IAPF_FCL_MODULE_FROM_BINDIR}\"")

# Position-independent: it is linked into the Python extension module as well.
set_target_properties(iapf_cli_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
iapf_configure_own_target(iapf_cli_io)

if(IAPF_BUILD_CLI)
  # iapf_sim's FCL backend, opened at run time only by scenarios with distance_backend: fcl
  # (fcl_backend.hpp): FCL, octomap and libccd cost every other run 8 ms of start-up.
  add_library(iapf_fcl_backend MODULE fcl_module/fcl_backend_module.cpp)
  target_link_libraries(iapf_fcl_backend PRIVATE iapf::iapf)
  set_target_properties(iapf_fcl_backend PROPERTIES
                        PREFIX "lib" C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
  iapf_configure_own_target(iapf_fcl_backend)

  add_executable(iapf_sim main.cpp)
  target_link_libraries(iapf_sim PRIVATE iapf_cli_io)
  # Start-up: resolving libstdc++'s and yaml-cpp's symbols at every start cost ~1.3 ms of the
  # ~2.3 ms `iapf_sim --version` took (docs/performance.md). Linked statically when the archives
  # exist (Debian's libyaml-cpp-dev ships libyaml-cpp.a), except under the sanitizers. The FCL
  # module, when opened, brings the shared libstdc++: the two never share an object (its
  # interface is C, fcl_module/abi.hpp).
  option(IAPF_STATIC_CLI_RUNTIME "Link iapf_sim with static libstdc++, libgcc and yaml-cpp" ON)
  find_library(IAPF_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
  mark_as_advanced(IAPF_YAML_CPP_ARCHIVE)
  if(IAPF_STATIC_CLI_RUNTIME AND IAPF_YAML_CPP_ARCHIVE AND NOT IAPF_SANITIZE
     AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_libraries(iapf_sim PRIVATE "${IAPF_YAML_CPP_ARCHIVE}")
    target_link_options(iapf_sim PRIVATE -static-libstdc++ -static-libgcc)
    message(STATUS "iapf: iapf_sim links libstdc++, libgcc and ${IAPF_YAML_CPP_ARCHIVE} statically")
  else()
    target_link_libraries(iapf_sim PRIVATE yaml-cpp)
  endif()
  # Nothing in iapf_sim calls FCL (its backend is the module above): --as-needed drops the
  # libraries that iapf::iapf's interface names but no symbol uses. cli.startup_libraries checks
  # that libfcl stays out.
  target_link_options(iapf_sim PRIVATE "LINKER:--as-needed")
  add_dependencies(iapf_sim iapf_fcl_backend)
  iapf_configure_own_target(iapf_sim)
  # A stable path for scripts/run.sh and the cli.* tests: <build>/iapf_sim.
  set_target_properties(iapf_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

  if(IAPF_INSTALL)
    install(TARGETS iapf_sim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
    install(TARGETS iapf_fcl_backend LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/iapf")
  endif()
endif()
