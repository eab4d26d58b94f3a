# The Python module `iapf` (package python/iapf/, extension iapf._core). Added by the top-level
# CMakeLists.txt when IAPF_BUILD_PYTHON is ON: by `pip install .` (scikit-build-core,
# pyproject.toml) and by scripts/test.sh, whose build tree then holds an importable package in
# <build>/python/ (the extension next to copies of python/iapf/*.py and tools/missions.py) for the
# python.module tests. The extension links iapf_cli_io, the CLI's loader and recorder.
# NumPy: its C API headers, for Controller.step()'s fast path (python/src/bindings.cpp).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_VARIABLE _iapf_nanobind_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _iapf_nanobind_rc)
  if(NOT _iapf_nanobind_rc EQUAL 0)
    message(FATAL_ERROR "iapf: IAPF_BUILD_PYTHON needs nanobind for ${Python_EXECUTABLE} "
                        "(scripts/setup-python.sh installs it into .venv/; or pip install "
                        "nanobind)")
  endif()
  set(nanobind_DIR "${_iapf_nanobind_dir}")
endif()
find_package(nanobind CONFIG REQUIRED)

set(_iapf_py_pkg "${PROJECT_BINARY_DIR}/python/iapf")
# NOMINSIZE: nanobind compiles a module at -Os by default, and this one holds the controllers and
# the simulator (iapf::Controller, iapf::Simulator instantiated in bindings.cpp): at -Os one
# Controller step took ~2.5x as long as at the project's -O3 (1.0-1.2 us against 0.38-0.42 us,
# bench/python_step.py's C++ step), for a module ~17 % smaller (917 KB against 1.1 MB).
nanobind_add_module(_core NB_STATIC NOMINSIZE src/bindings.cpp)
target_link_libraries(_core PRIVATE iapf_cli_io yaml-cpp)
target_include_directories(_core SYSTEM PRIVATE ${Python_NumPy_INCLUDE_DIRS})
iapf_configure_own_target(_core)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_iapf_py_pkg}")

# The pure-Python files next to the extension, so that <build>/python is an importable package.
# tools/missions.py (the mission generator, standard library only) ships as iapf._missions.
file(GLOB _iapf_py_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/iapf/*.py"
     "${CMAKE_CURRENT_SOURCE_DIR}/iapf/*.pyi" "${CMAKE_CURRENT_SOURCE_DIR}/iapf/py.typed")
set(_iapf_py_copies)
foreach(_src IN LISTS _iapf_py_sources)
  get_filename_component(_name "${_src}" NAME)
  add_custom_command(OUTPUT "${_iapf_py_pkg}/${_name}"
                     COMMAND "${CMAKE_COMMAND}" -E copy "${_src}" "${_iapf_py_pkg}/${_name}"
                     DEPENDS "${_src}" VERBATIM)
  list(APPEND _iapf_py_copies "${_iapf_py_pkg}/${_name}")
endforeach()
add_custom_command(OUTPUT "${_iapf_py_pkg}/_missions.py"
                   COMMAND "${CMAKE_COMMAND}" -E copy "${PROJECT_SOURCE_DIR}/tools/missions.py"
                           "${_iapf_py_pkg}/_missions.py"
                   DEPENDS "${PROJECT_SOURCE_DIR}/tools/missions.py" VERBATIM)
add_custom_target(iapf_python ALL DEPENDS _core ${_iapf_py_copies} "${_iapf_py_pkg}/_missions.py")

if(SKBUILD)  # pip install .: the wheel's iapf/ folder
  install(TARGETS _core LIBRARY DESTINATION iapf)
  install(FILES ${_iapf_py_sources} DESTINATION iapf)
  install(FILES "${PROJECT_SOURCE_DIR}/tools/missions.py" DESTINATION iapf RENAME _missions.py)
endif()

# Type stubs of the extension, generated from its signatures and docstrings (nanobind.stubgen),
# imported as the top-level module `_core` from the package folder (which imports numpy, for
# its C API, as the package does).
nanobind_add_stub(iapf_core_stub MODULE _core OUTPUT "${_iapf_py_pkg}/_core.pyi"
                  PYTHON_PATH "${_iapf_py_pkg}" DEPENDS _core)
add_dependencies(iapf_python iapf_core_stub)
if(SKBUILD)
  install(FILES "${_iapf_py_pkg}/_core.pyi" DESTINATION iapf)
endif()
