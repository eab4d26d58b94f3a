# bench.swarm_float_lists' driver: the float swarm flown with the broadphase (grids and candidate
# lists) and with the all-pairs scan must end in the same state. iapf_swarm_bench prints, per
# repetition, a checksum of the end state (the sum of every position, %.17g): two runs agree only
# if the trajectories do, to the last bit in practice. The simulator's own bit-identity tests are
# in double (tests/sim); this one covers float, where the candidate lists' rebuild margin differs.
#
#   cmake -DSWARM=path/to/iapf_swarm_bench -P same_end_state.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT SWARM)
  message(FATAL_ERROR "usage: cmake -DSWARM=EXE -P same_end_state.cmake")
endif()
# 800 bodies (grids and lists in use), 400 steps of up to 0.5 m: the lists are rebuilt many times.
set(_common --n 400 --m 400 --threads 2 --reps 1 --steps 400 --float)
set(_sums)
foreach(_bp on off)
  execute_process(COMMAND "${SWARM}" ${_common} --broadphase ${_bp}
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "iapf_swarm_bench --broadphase ${_bp} failed (${_rc}):\n${_err}")
  endif()
  string(REGEX MATCH "\"checksum\": \"([^\"]+)\"" _m "${_out}")
  if(NOT _m)
    message(FATAL_ERROR "iapf_swarm_bench --broadphase ${_bp}: no checksum in its output:\n${_out}")
  endif()
  list(APPEND _sums "${CMAKE_MATCH_1}")
  message(STATUS "--broadphase ${_bp}: end-state checksum ${CMAKE_MATCH_1}")
endforeach()
list(GET _sums 0 _a)
list(GET _sums 1 _b)
if(NOT _a STREQUAL _b)
  message(FATAL_ERROR "the float swarm ends elsewhere with the broadphase (${_a}) than with all "
                      "pairs (${_b})")
endif()
