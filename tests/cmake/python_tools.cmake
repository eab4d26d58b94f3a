# python.* tests (label "python"): the Python tools tools/plot_run.py, compare.py, reproduce.py.
# include()d from tests/CMakeLists.txt. The drivers are in tests/python/ and run under CMake's
# Python3; those that need matplotlib re-run themselves under the repository's .venv/bin/python.
#   python.setup       scripts/setup-python.sh makes .venv/ (fixture). Exit 77 = SKIP: pip could
#                      not install tools/requirements.txt (e.g. offline); then the tests that
#                      need matplotlib skip too (they exit 77 when .venv lacks it)
#   python.sim_short   iapf_sim scenarios/diamond.yaml --duration 20 (fixture for plot_run)
#   python.plot_run    the four PNGs exist, are valid, > 20 kB and not blank; --only/--prefix; a
#                      run directory without pairs.csv gives exit 2 and a message naming it
#   python.compare     one table, 4 rows, values equal to the summary.json files; exit 0 when
#                      no UAV arrives, 1 when a simulation fails, 2 without iapf_sim
#   python.reproduce   tools/reproduce.py into the build tree, tiny ensembles: 6 claims, 6
#                      verdicts, intervals, figures; a foreign PNG survives; git status unchanged
# Run them alone with `ctest -L python`.

if(NOT TARGET iapf_sim)
  message(STATUS "iapf: no iapf_sim target, the python.* tests are not added")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "iapf: no python3, the python.* tests are not added")
  return()
endif()

set(_iapf_py_dir "${PROJECT_SOURCE_DIR}/tests/python")
set(_iapf_py_out "${PROJECT_BINARY_DIR}/python_tools")

add_test(NAME python.setup COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/setup-python.sh")
set_tests_properties(python.setup PROPERTIES
  LABELS python
  TIMEOUT 900                     # a first install downloads matplotlib and numpy
  SKIP_RETURN_CODE 77
  FIXTURES_SETUP iapf_python_venv
  RESOURCE_LOCK iapf_python_venv)  # one pip at a time in .venv/

add_test(NAME python.sim_short
  COMMAND $<TARGET_FILE:iapf_sim> "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml"
          --duration 20 --record-interval 0.5 --out "${_iapf_py_out}/short" --quiet)
set_tests_properties(python.sim_short PROPERTIES
  LABELS python TIMEOUT 120 FIXTURES_SETUP iapf_python_run)

add_test(NAME python.plot_run
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_plot_run.py"
          "${_iapf_py_out}/short" "${_iapf_py_out}/plots")
set_tests_properties(python.plot_run PROPERTIES
  LABELS python TIMEOUT 120 SKIP_RETURN_CODE 77
  FIXTURES_REQUIRED "iapf_python_venv;iapf_python_run")

add_test(NAME python.compare
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_compare.py"
          $<TARGET_FILE:iapf_sim> "${_iapf_py_out}/compare")
set_tests_properties(python.compare PROPERTIES LABELS python TIMEOUT 120)

add_test(NAME python.reproduce
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_reproduce.py"
          $<TARGET_FILE:iapf_sim> "${_iapf_py_out}/reproduce")
set_tests_properties(python.reproduce PROPERTIES
  LABELS python TIMEOUT 600 SKIP_RETURN_CODE 77
  FIXTURES_REQUIRED iapf_python_venv)

#   python.replay      tools/replay.py on the diamond in headless chromium (the test runs
#                      scripts/install-browser.sh): two slider positions drawn and different, an
#                      empty and truncated HTML rejected, offline, sizes; 77 = no browser/plotly
add_test(NAME python.replay
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_replay.py"
          $<TARGET_FILE:iapf_sim> "${_iapf_py_out}/replay")
set_tests_properties(python.replay PROPERTIES
  LABELS python TIMEOUT 900 SKIP_RETURN_CODE 77 COST 2000
  FIXTURES_REQUIRED iapf_python_venv
  RESOURCE_LOCK iapf_browser)

# python.missions: tools/missions.py (standard library only, no venv): the issue-10 envelope,
# reproducibility, a small run of missions x algorithms, resume, a missing simulator.
add_test(NAME python.missions
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_missions.py"
          $<TARGET_FILE:iapf_sim> "${_iapf_py_out}/missions")
set_tests_properties(python.missions PROPERTIES LABELS python TIMEOUT 600)

# python.comm_sweep: tools/comm_sweep.py --quick on 2 points writes its CSV and report (stdlib).
add_test(NAME python.comm_sweep
  COMMAND "${Python3_EXECUTABLE}" "${_iapf_py_dir}/test_comm_sweep.py"
          $<TARGET_FILE:iapf_sim> "${_iapf_py_out}/comm_sweep")
set_tests_properties(python.comm_sweep PROPERTIES LABELS python TIMEOUT 300)
