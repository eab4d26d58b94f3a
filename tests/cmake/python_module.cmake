# python.module* tests (label "python"): the Python module iapf (python/, docs/python.md), under
# pytest, with the interpreter it was built for (.venv/bin/python: scripts/test.sh configures the
# tree with it). The module is imported from <build>/python, built by this tree; only
# python.pip_install builds it a second time, the way users do (pip install .), in a build folder
# kept in <build>/pip-build so that later runs recompile only what changed, and with this tree's
# compiler, generator and launcher: with ccache (scripts/test.sh) nothing is compiled twice.
#   python.module       tables, summary and errors equal iapf_sim's; controllers (float, double)
#                       against the simulator; the GIL released; stubs
#   python.sweep        python -m iapf.sweep on a 2-worker local cluster (127.0.0.1): rows,
#                       trajectories, resume, missions, --scheduler, plots, 14 bad specs
#   python.pip_install  pip install . --target <build>/pip-target; the diamond tests on it
#   python.figures      tools/python_figures.py: Fig. 4-6 from Python equal plot_run.py's from
#                       the CLI's CSV files, pixel for pixel (within 0.2 %)
if(NOT TARGET _core OR NOT TARGET iapf_sim)
  message(STATUS "iapf: no Python module (IAPF_BUILD_PYTHON is OFF), the python.module* tests "
                 "are not added")
  return()
endif()

set(_iapf_pm_dir "${PROJECT_SOURCE_DIR}/tests/python_module")
set(_iapf_pm_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${_iapf_pm_dir}"
  "IAPF_SIM=$<TARGET_FILE:iapf_sim>"
  "PYTHONDONTWRITEBYTECODE=1")
foreach(_t module sweep figures)
  add_test(NAME python.${_t}
    COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider
            "${_iapf_pm_dir}/test_${_t}.py")
  set_tests_properties(python.${_t} PROPERTIES
    LABELS python TIMEOUT 300 ENVIRONMENT "${_iapf_pm_env}"
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}")
endforeach()
# Two worker processes of its own: not alongside the other CPU-heavy tests' peak.
set_tests_properties(python.sweep PROPERTIES PROCESSORS 2)

add_test(NAME python.pip_install
  COMMAND "${Python_EXECUTABLE}" "${_iapf_pm_dir}/pip_install.py" "${PROJECT_SOURCE_DIR}"
          "${PROJECT_BINARY_DIR}/pip-target" "${PROJECT_BINARY_DIR}/pip-build"
          "--launcher=${CMAKE_CXX_COMPILER_LAUNCHER}" "--generator=${CMAKE_GENERATOR}"
          "--cxx=${CMAKE_CXX_COMPILER}")
set_tests_properties(python.pip_install PROPERTIES
  LABELS python TIMEOUT 900 COST 5000 PROCESSORS 2
  ENVIRONMENT
    "IAPF_SIM=$<TARGET_FILE:iapf_sim>;PYTHONDONTWRITEBYTECODE=1;CMAKE_BUILD_PARALLEL_LEVEL=2")
