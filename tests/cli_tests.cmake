# cli.* tests: iapf_sim end to end. include()d from tests/CMakeLists.txt when the iapf_sim target
# exists. The driver is tests/cli/cli_test.py (python3, standard library only); each case exits 0
# only when every one of its checks passed.
#   cli.help, cli.version, cli.usage_errors     command line
#   cli.run.*                                    runs of the small scenarios in tests/cli/scenarios:
#                                                exit status, CSV headers, row counts, recorded
#                                                times, summary consistency, no temporaries
#   cli.check_fails                              --check exits 3 when a UAV does not arrive
#   cli.diamond_check                            scenarios/diamond.yaml passes --check
#   cli.invalid.<fixture>                        tests/cli/invalid/*.yaml: exit 2, the expected
#                                                FILE:LINE: message, no output written
#   cli.unwritable_out, cli.sigint               failures leave no output behind

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "iapf: no python3, the cli.* tests are not added")
  return()
endif()

set(_cli_driver "${PROJECT_SOURCE_DIR}/tests/cli/cli_test.py")
set(_cli_dir "${PROJECT_SOURCE_DIR}/tests/cli")
set(_cli_out "${PROJECT_BINARY_DIR}/cli_out")
set(_cli_two "${_cli_dir}/scenarios/two_uavs_sphere.yaml")
set(_cli_one "${_cli_dir}/scenarios/one_uav_moving_obstacles.yaml")

function(iapf_cli_test name)
  add_test(NAME ${name} COMMAND "${Python3_EXECUTABLE}" "${_cli_driver}" ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 120)
endfunction()

iapf_cli_test(cli.help help $<TARGET_FILE:iapf_sim>)
iapf_cli_test(cli.version version $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/include/iapf/version.hpp")
iapf_cli_test(cli.usage_errors usage $<TARGET_FILE:iapf_sim> "${_cli_two}")

# Two UAVs and a sphere: stops when both arrived; rows every 0.5 s (10 steps) and at the end.
iapf_cli_test(cli.run.two_uavs_sphere run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/two_uavs_sphere" --uavs 2 --interval 0.5 --static 1
              --stdout "stopped: all UAVs arrived" --stdout "check           passed"
              -- --check)
# One UAV, every step recorded: exactly 31 recorded times; the moving sphere at each of them.
iapf_cli_test(cli.run.one_uav_moving_obstacles run $<TARGET_FILE:iapf_sim> "${_cli_one}"
              "${_cli_out}/one_uav_moving_obstacles" --uavs 1 --records 31 --interval 0.1
              --static 2 --moving 1 --stdout "min separation  n/a (one UAV)")
# Command-line overrides reach the run: --record-interval 0.25 with dt 0.1 rounds to 3 steps.
iapf_cli_test(cli.run.record_interval_flag run $<TARGET_FILE:iapf_sim> "${_cli_one}"
              "${_cli_out}/record_interval_flag" --uavs 1 --records 11 --interval 0.3
              --static 2 --moving 1 --stderr "recording every 3 steps"
              -- --record-interval 0.25)
iapf_cli_test(cli.run.set_and_algorithm run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/set_and_algorithm" --uavs 2 --interval 1 --static 1
              --stdout "algorithm       A3:" --stdout "1.5 s of 1.5 s"
              -- --set time.record_interval=1 --set "obstacles[0].radius=3" --algorithm ref27
                 --duration 1.5)
# --check fails (exit 3) when the run is cut short before anybody arrives.
iapf_cli_test(cli.check_fails run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/check_fails" --rc 3 --uavs 2 --interval 0.5 --static 1
              --stdout "FAILED: UAV 1 did not arrive" --stdout "UAV 2 did not arrive"
              -- --check --duration 2)
# The paper's scenario (§5.1). Whether it passes --check depends on the model tuning.
iapf_cli_test(cli.diamond_check run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/diamond"
              --uavs 4 --interval 0.5 --static 8 --moving 1 -- --check)

file(GLOB _cli_invalid CONFIGURE_DEPENDS "${_cli_dir}/invalid/*.yaml")
list(SORT _cli_invalid)
list(LENGTH _cli_invalid _cli_invalid_count)
if(_cli_invalid_count LESS 12)
  message(WARNING "iapf: only ${_cli_invalid_count} invalid-scenario fixtures in tests/cli/invalid")
endif()
foreach(_fixture IN LISTS _cli_invalid)
  get_filename_component(_name "${_fixture}" NAME_WE)
  iapf_cli_test(cli.invalid.${_name} invalid $<TARGET_FILE:iapf_sim> "${_cli_out}/invalid"
                "${_fixture}")
endforeach()

iapf_cli_test(cli.unwritable_out unwritable $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/unwritable")
iapf_cli_test(cli.sigint sigint $<TARGET_FILE:iapf_sim> "${_cli_two}" "${_cli_out}/sigint")
