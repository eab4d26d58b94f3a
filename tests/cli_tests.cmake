# cli.* tests: iapf_sim end to end. include()d from tests/CMakeLists.txt when the iapf_sim target
# exists. The driver is tests/cli/cli_test.py (python3, standard library only); each case exits 0
# only when every one of its checks passed.
#   cli.help, cli.version, cli.usage_errors     command line
#   cli.run.*                                    runs of the small scenarios in tests/cli/scenarios:
#                                                exit status, CSV headers, row counts, recorded
#                                                times, summary consistency, no temporaries; every
#                                                run also checks metrics.csv, pairs.csv and
#                                                summary.json against each other, trajectories.csv
#                                                and the terminal summary
#   cli.metrics.*                                every step recorded: the driver recomputes the
#                                                streaming metrics (min separation, encounter,
#                                                recovery, consensus, collisions, stagnation) from
#                                                the CSV files and compares them with summary.json
#   cli.check_fails                              --check exits 3 when a UAV does not arrive
#   cli.diamond_check                            scenarios/diamond.yaml passes --check
#   cli.fcl_backend, cli.startup_libraries       the FCL backend module: same flight, clear error
#                                                when missing; iapf_sim starts without FCL
#   cli.durable                                  --durable writes the same bytes
#   cli.invalid.<fixture>                        tests/cli/invalid/*.yaml: exit 2, the expected
#                                                FILE:LINE: message, no output written
#   cli.unwritable_out, cli.sigint               failures and signals (all but SIGKILL) leave no
#                                                temporary; an earlier result survives unchanged
#   cli.concurrent                               a second run into the same --out fails at once
#   cli.thread_limit                             threads that cannot be created: exit 1, no hang
#   cli.names                                    names escaped on the terminal and in JSON
#   cli.bounds                                   input size and error-count limits
#   cli.output_size                              output size estimated, refused above a limit
#   cli.threads.*                                --threads 1, 2 and 3 write the same bytes;
#                                                cli.threads.swarm_300 is big enough (300 UAVs,
#                                                636 obstacles) that the Simulator uses its pool
#   cli.pairs.*                                  --pairs linked / none / all select pairs.csv rows
#   cli.swarm_300                                a generated 300-UAV scenario end to end in seconds;
#                                                pairs.csv (--pairs auto) holds only graph edges
#   cli.run.two_uavs_edges, cli.graph_edges.*    graph.edges (the sparse graph): runs, and writes the
#                                                same bytes as the same graph as graph.adjacency
#   cli.threads.swarm_300_lossy, cli.run.diamond_lossy, cli.communication.zero_block
#                                                communication, sensing noise, acceleration lag:
#                                                thread-independent, --check passes, and all-zero
#                                                values write today's bytes
#   cli.unit.*                                   tests/cli/test_*.cpp: the CLI's own C++ (the
#                                                CSV numbers against std::to_chars)

# The CLI's C++ units, laid out like src/cli (tests/cli/test_X.cpp tests src/cli/X.hpp).
file(GLOB IAPF_CLI_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.cpp")
if(IAPF_CLI_TEST_SOURCES)
  add_executable(iapf_cli_tests $<TARGET_OBJECTS:iapf_catch_main> ${IAPF_CLI_TEST_SOURCES})
  target_link_libraries(iapf_cli_tests PRIVATE iapf_cli_io Catch2::Catch2)
  iapf_configure_test_program(iapf_cli_tests)
  catch_discover_tests(iapf_cli_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "cli.unit."
                       PROPERTIES LABELS cli)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  # Not a silent return: without python3 ~120 cli.* tests would vanish and the suite still pass.
  message(SEND_ERROR "iapf: the cli.* tests need python3 (tests/cli/cli_test.py): install "
                     "python3, or configure with -DIAPF_BUILD_CLI=OFF or -DIAPF_BUILD_TESTS=OFF")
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
# Metrics (docs/metrics.md) with every step recorded, so that summary.json must equal what the
# driver recomputes from the CSV files.
iapf_cli_test(cli.metrics.two_uavs_every_step run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/metrics_two_uavs" --uavs 2 --interval 0.05 --static 1
              --json "thresholds.encounter_distance=10" --json "thresholds.formation_tolerance=2"
              --json "collisions.uav_uav.count=0" --json "last_obstacle_encounter=number"
              --json "formation_recovery.time=number" --json "velocity_consensus_time=null"
              --json "check.passed=true" -- --record-interval 0)
# Thresholds from the command line reach the metrics; an encounter distance of 0 means no
# encounter (the UAVs never touch the sphere), so the recovery has no "after".
iapf_cli_test(cli.metrics.thresholds run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/metrics_thresholds" --uavs 2 --interval 0.05 --static 1
              --json "thresholds.encounter_distance=0" --json "thresholds.hold_time=2"
              --json "thresholds.velocity_tolerance=0.5" --json "last_obstacle_encounter=null"
              --json "formation_recovery.after_encounter=null"
              --stdout "last encounter  none (no UAV came within 0 m of an obstacle)"
              -- --record-interval 0 --set metrics.encounter_distance=0
                 --set metrics.hold_time=2 --set metrics.velocity_tolerance=0.5)
# metrics.enabled: false: the streaming metrics are null, the per-instant CSV files stay.
iapf_cli_test(cli.metrics.disabled run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/metrics_disabled" --uavs 2 --interval 0.5 --static 1
              --stdout "metrics         disabled" --json "metrics_enabled=false"
              --json "collisions.uav_uav.count=null" --json "uavs[0].stagnated=null"
              --json "check.passed=true" -- --set metrics.enabled=false --check)
# No obstacles: no clearance, no encounter; recovery and consensus from the start.
iapf_cli_test(cli.metrics.no_obstacles run $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/metrics_no_obstacles" --uavs 2 --interval 0.05
              --json "obstacles=[]" --json "min_clearance.distance=null"
              --json "last_obstacle_encounter=null" --json "formation_recovery.time=0"
              --json "formation_recovery.after_encounter=null"
              --stdout "last encounter  n/a (no obstacles)"
              -- --set "obstacles=[]" --record-interval 0)
# A UAV held still far from its target stagnates: UAV 1 starts with max_speed ~ 0.
iapf_cli_test(cli.metrics.stagnation run $<TARGET_FILE:iapf_sim> "${_cli_one}"
              "${_cli_out}/metrics_stagnation" --uavs 1 --interval 0.1 --static 2 --moving 1
              --json "uavs[0].stagnated=true" --json "uavs[0].stagnation_time=0"
              --json "uavs[0].stagnation_position=[0,0,10]" --stdout "yes, from t = 0 s"
              -- --set dynamics.max_speed=0.01 --set "uavs[0].velocity=[0,0,0]"
                 --set metrics.stagnation_time=2
                 --record-interval 0)
# The paper's two diamond scenarios, every step recorded, with A4 and with A3 (which does not
# repel the moving sphere at all, docs/model.md).
foreach(_scenario diamond diamond_crossing)
  foreach(_alg A3 A4)
    iapf_cli_test(cli.metrics.${_scenario}_${_alg} run $<TARGET_FILE:iapf_sim>
                  "${PROJECT_SOURCE_DIR}/scenarios/${_scenario}.yaml"
                  "${_cli_out}/metrics_${_scenario}_${_alg}" --uavs 4 --interval 0.05
                  --static 8 --moving 1 --json "algorithm=\"${_alg}\""
                  --json "thresholds.encounter_distance=20"
                  -- --algorithm ${_alg} --record-interval 0)
  endforeach()
endforeach()

# A UAV that makes no progress is trapped, and --check fails on it (issue 10): UAV 1 held still
# by max_speed ~ 0, with a 2 s window.
iapf_cli_test(cli.check_trapped run $<TARGET_FILE:iapf_sim> "${_cli_one}"
              "${_cli_out}/check_trapped" --rc 3 --uavs 1 --interval 0.1 --static 2 --moving 1
              --json "uavs[0].trapped=true" --json "uavs[0].trapped_time=0"
              --json "trapped=true" --json "thresholds.trapped_window=2"
              --stdout "UAV 1 trapped from t = 0 s (no 1 m of progress for 2 s)"
              -- --set dynamics.max_speed=0.01 --set "uavs[0].velocity=[0,0,0]"
                 --set metrics.trapped_window=2 --duration 5 --check)
# Contacts between two samples (issue 13, item 2): A1 carries UAV 1 through a 1 m sphere in one
# 1 s step, and two UAVs pass through each other between samples 5 m and 15 m apart. Both samples
# are clear, so the sampled statistics say "none"; the swept segments fail --check.
iapf_cli_test(cli.check_tunnel_obstacle run $<TARGET_FILE:iapf_sim>
              "${_cli_dir}/scenarios/tunnel_obstacle.yaml" "${_cli_out}/check_tunnel_obstacle"
              --rc 3 --uavs 2 --interval 1 --static 1
              --json "collisions.between_steps.uav_obstacle.count=1"
              --json "collisions.between_steps.uav_obstacle.first_time=~10.5"
              --json "collisions.between_steps.uav_obstacle.deepest.distance=~-1"
              --json "collisions.between_steps.uav_obstacle.deepest.uav=1"
              --json "collisions.between_steps.uav_obstacle.deepest.obstacle=0"
              --json "collisions.between_steps.uav_uav.count=0"
              --json "min_clearance.distance=~4" --json "check.passed=false"
              --stdout "1 UAV-obstacle contact between steps, first at t = 10.5 s (deepest -1 m, UAV 1 through obstacles[0])"
              -- --check)
iapf_cli_test(cli.check_tunnel_pair run $<TARGET_FILE:iapf_sim>
              "${_cli_dir}/scenarios/tunnel_pair.yaml" "${_cli_out}/check_tunnel_pair"
              --rc 3 --uavs 2 --interval 1
              --json "collisions.between_steps.uav_uav.count=1"
              --json "collisions.between_steps.uav_uav.first_time=~10.25"
              --json "collisions.between_steps.uav_uav.deepest.other_uav=2"
              --json "min_separation.distance=~5" --json "collisions.uav_uav.count=0"
              --stdout "1 UAV-UAV contact between steps, first at t = 10.25 s (closest 0 m, UAV 1 and UAV 2)"
              -- --check)
# The robust algorithm (ours) on the paper's two scenarios: --check passes (arrival, separation,
# clearance at every step, not trapped), |u| within 2 g.
foreach(_scenario diamond diamond_crossing)
  iapf_cli_test(cli.robust.${_scenario} run $<TARGET_FILE:iapf_sim>
                "${PROJECT_SOURCE_DIR}/scenarios/${_scenario}.yaml"
                "${_cli_out}/robust_${_scenario}" --uavs 4 --interval 0.5 --static 8 --moving 1
                --json "algorithm=\"robust\"" --json "trapped=false"
                --json "control.acceleration_limit=19.6" --json "collisions.uav_uav.count=0"
                --json "collisions.uav_obstacle.count=0" --stdout "check           passed"
                -- --algorithm robust --check)
endforeach()

# A pocket (mission 624 of tools/missions.py, seed 2026): UAV 2 meets a 6 m gap between two tall
# cylinders. With the simulator's EscapeMemory (virtual obstacles) robust goes round and every UAV
# arrives; stateless (virtual_obstacle_lifetime 0) UAV 2 turns back and forth at the gap's mouth.
set(_cli_pocket "${_cli_dir}/scenarios/pocket.yaml")
iapf_cli_test(cli.robust.pocket_virtual_obstacles run $<TARGET_FILE:iapf_sim> "${_cli_pocket}"
              "${_cli_out}/pocket" --uavs 3 --interval 10 --static 30 --moving 3
              --json "uavs[1].arrived=true" --json "collisions.uav_obstacle.count=0"
              -- --algorithm robust)
iapf_cli_test(cli.robust.pocket_stateless run $<TARGET_FILE:iapf_sim> "${_cli_pocket}"
              "${_cli_out}/pocket_stateless" --uavs 3 --interval 10 --static 30 --moving 3
              --json "uavs[1].arrived=false" --json "uavs[1].trapped=true"
              -- --algorithm robust
                 --set controller.robust.virtual_obstacle_lifetime=0)

# The paper's scenario (§5.1). Whether it passes --check depends on the model tuning.
iapf_cli_test(cli.diamond_check run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/diamond"
              --uavs 4 --interval 0.5 --static 8 --moving 1 -- --check)

# The FCL backend is a module opened at run time (src/cli/fcl_backend.hpp): it flies what the
# closed form flies, and a missing module is a clear error; start-up loads no FCL at all.
iapf_cli_test(cli.fcl_backend fcl_backend $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/fcl_backend")
iapf_cli_test(cli.startup_libraries libraries $<TARGET_FILE:iapf_sim>)
# --durable (fsync before the renames) changes no byte of the output.
iapf_cli_test(cli.durable same $<TARGET_FILE:iapf_sim> "${_cli_out}/durable"
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml"
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" -- --quiet --b --durable)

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

# --threads changes no output byte (the wall time on stdout aside): the diamond with its moving
# sphere, and the 2-UAV scenario with every step recorded.
iapf_cli_test(cli.threads.diamond_crossing threads $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond_crossing.yaml" "${_cli_out}/threads_diamond"
              -- --duration 40)
iapf_cli_test(cli.threads.every_step threads $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/threads_two" -- --record-interval 0 --pairs all)
# The two above fit in one chunk of 64 UAVs, so the Simulator steps them on the calling thread
# whatever --threads says. 300 UAVs (5 chunks) and 600 more obstacles (3 chunks, 301 moving: 2
# chunks) share every step out to the pool; every step recorded.
iapf_cli_test(cli.threads.swarm_300 threads_swarm $<TARGET_FILE:iapf_sim>
              "${_cli_out}/threads_swarm" 300 600 -- --record-interval 0)
set_tests_properties(cli.threads.swarm_300 PROPERTIES TIMEOUT 300)  # three runs, ASan too
# The radio, sensing noise and acceleration lag (communication.hpp, sensing.hpp, dynamics.hpp),
# each key set from the command line on a swarm file that has none of them: 30 % loss in bursts
# of 3, 0.2 s delay + 0.05 s jitter, 10 Hz broadcast, a range, noise, a lag. The link model and
# the noise draw from counter-based random numbers, so --threads 1, 2 and 3 write the same bytes.
set(_cli_lossy --set communication.loss=0.3 --set communication.burst_length=3
               --set communication.delay=0.2 --set communication.jitter=0.05
               --set communication.period=0.1 --set communication.range=100
               --set communication.seed=9 --set sensing.position_noise=0.05
               --set sensing.velocity_noise=0.02 --set sensing.seed=4
               --set dynamics.acceleration_lag=0.2 --set controller.message_timeout=1)
iapf_cli_test(cli.threads.swarm_300_lossy threads_swarm $<TARGET_FILE:iapf_sim>
              "${_cli_out}/threads_swarm_lossy" 300 600 -- --record-interval 0 ${_cli_lossy})
set_tests_properties(cli.threads.swarm_300_lossy PROPERTIES TIMEOUT 300)
# The diamond through that link still arrives without collisions (--check), and its output
# files are consistent with each other and the summary.
iapf_cli_test(cli.run.diamond_lossy run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/diamond_lossy"
              --uavs 4 --interval 0.5 --static 8 --moving 1 --stdout "check           passed"
              -- --check ${_cli_lossy} --set controller.extrapolate_messages=true)
# Without the new sections, or with every value zero, the outputs are today's, byte for byte
# (trajectories.csv, obstacles.csv, metrics.csv, pairs.csv, summary.json and the terminal).
iapf_cli_test(cli.communication.zero_block same $<TARGET_FILE:iapf_sim>
              "${_cli_out}/communication_zero" "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml"
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" -- --quiet --record-interval 0
              --pairs linked
              --b --set "communication={period: 0, delay: 0, jitter: 0, loss: 0, burst_length: 0, range: 0, seed: 0}"
                  --set "sensing.position_noise=0" --set "sensing.velocity_noise=0"
                  --set "sensing.seed=0" --set "dynamics.acceleration_lag=0"
                  --set "controller.extrapolate_messages=false"
                  --set "controller.message_future_tolerance=0")

# --pairs: linked (the diamond's 4 edges of Eq. 42), none (header only), all (every pair).
iapf_cli_test(cli.pairs.linked run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/pairs_linked"
              --uavs 4 --interval 0.5 --static 8 --moving 1 --expect-pairs "1-2,1-3,2-4,3-4"
              -- --pairs linked --duration 30)
iapf_cli_test(cli.pairs.none run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/pairs_none"
              --uavs 4 --interval 0.5 --static 8 --moving 1 --expect-pairs none
              --stdout "pairs.csv (0 rows)" -- --pairs none --duration 30)
iapf_cli_test(cli.pairs.all run $<TARGET_FILE:iapf_sim>
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" "${_cli_out}/pairs_all"
              --uavs 4 --interval 0.5 --static 8 --moving 1 -- --pairs all --duration 30)
iapf_cli_test(cli.swarm_300 swarm $<TARGET_FILE:iapf_sim> "${_cli_out}/swarm" 300)
# graph.edges, the sparse form of the graph: a valid scenario file runs and passes --check, and
# writes the same bytes as the same scenario with graph.adjacency (every step recorded, every
# pair); the diamond with its graph replaced by edges from the command line, the same.
set(_cli_edges "${_cli_dir}/scenarios/two_uavs_edges.yaml")
iapf_cli_test(cli.run.two_uavs_edges run $<TARGET_FILE:iapf_sim> "${_cli_edges}"
              "${_cli_out}/two_uavs_edges" --uavs 2 --interval 0.5 --static 1
              --stdout "stopped: all UAVs arrived" --stdout "check           passed"
              -- --check)
iapf_cli_test(cli.graph_edges.two_uavs same $<TARGET_FILE:iapf_sim> "${_cli_out}/edges_two"
              "${_cli_two}" "${_cli_edges}" -- --quiet --record-interval 0 --pairs all)
iapf_cli_test(cli.graph_edges.diamond same $<TARGET_FILE:iapf_sim> "${_cli_out}/edges_diamond"
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml"
              "${PROJECT_SOURCE_DIR}/scenarios/diamond.yaml" -- --quiet --duration 60
              --pairs linked
              --b --set "graph={undirected: true, edges: [[1, 2, 2], [1, 3, 2], [2, 4, 2], [3, 4, 2]]}")

iapf_cli_test(cli.unwritable_out unwritable $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/unwritable")
# 77: root with no way to drop privileges for the read-only-directory check (reported as skipped).
set_tests_properties(cli.unwritable_out PROPERTIES SKIP_RETURN_CODE 77)
iapf_cli_test(cli.sigint sigint $<TARGET_FILE:iapf_sim> "${_cli_two}" "${_cli_out}/sigint")
# One run at a time per --out folder (DIR/.iapf_sim.lock): the second fails at once, SIGKILL
# releases the lock, two runs started together leave one consistent result (issue 13, item 1).
iapf_cli_test(cli.concurrent concurrent $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/concurrent")
# Names with ANSI escapes and control characters are escaped on the terminal, and summary.json
# stays valid UTF-8 JSON for a scenario file name that is not UTF-8 (issue 13, item 7).
iapf_cli_test(cli.names names $<TARGET_FILE:iapf_sim> "${_cli_two}" "${_cli_out}/names")
# Input bounds: /dev/zero and an endless FIFO stop at 64 MiB, a NUL byte is an error, and a flood
# of errors is listed up to 100 and counted, in well under the limit (issue 13, item 9).
iapf_cli_test(cli.bounds bounds $<TARGET_FILE:iapf_sim> "${_cli_out}/bounds")
# The output size is estimated before the run and refused above --max-output-size (issue 13,
# item 6).
iapf_cli_test(cli.output_size output_size $<TARGET_FILE:iapf_sim> "${_cli_two}"
              "${_cli_out}/output_size")
# Worker threads that cannot be created (--threads 1024 under a 2 GiB address-space limit): exit
# 1 with a clear message, not a hang (issue 13, item 3). Not under ASan: its shadow memory cannot
# be reserved under `ulimit -v` at all; the [thread_pool] unit tests inject the same failure there.
if(NOT IAPF_SANITIZE)
  iapf_cli_test(cli.thread_limit thread_limit $<TARGET_FILE:iapf_sim> "${_cli_two}"
                "${_cli_out}/thread_limit")
endif()

# Acceptance (issue "walking skeleton", done-when): both diamond scenarios run with every step
# recorded, then tools/check_run.py re-checks the CSV files with its own obstacle geometry: every
# UAV ends within the arrival tolerance, no two UAVs closer than the safety distance, no UAV inside
# an obstacle (the moving one included), no NaN. The two numbers are the scenarios' own
# stop.arrival_tolerance and safety.uav_separation.
foreach(_scenario diamond diamond_crossing)
  add_test(NAME accept.${_scenario}.run
           COMMAND $<TARGET_FILE:iapf_sim> "${PROJECT_SOURCE_DIR}/scenarios/${_scenario}.yaml"
                   --out "${_cli_out}/accept_${_scenario}" --record-interval 0 --check --quiet)
  set_tests_properties(accept.${_scenario}.run PROPERTIES LABELS accept TIMEOUT 120
                       FIXTURES_SETUP accept_${_scenario})
  add_test(NAME accept.${_scenario}.csv_check
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/tools/check_run.py"
                   "${_cli_out}/accept_${_scenario}" --arrival-tolerance 2.0 --separation 2.0)
  set_tests_properties(accept.${_scenario}.csv_check PROPERTIES LABELS accept TIMEOUT 120
                       FIXTURES_REQUIRED accept_${_scenario})
endforeach()
