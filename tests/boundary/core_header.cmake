# boundary.core.<header>: one core header (include/iapf/*.hpp, fields/*.hpp) compiled alone with
# only include/ and Eigen on the include path, without exceptions and RTTI, and every file it
# includes checked: no FCL header, no threading header. So iapf::core stays Eigen only, header by
# header (a header that compiles only because another one included FCL first fails here).
#   cmake -DCXX=... -DHEADER=iapf/controller.hpp -DINCLUDE_DIR=... -DEIGEN_DIRS=... -DWORK=... -P
foreach(v CXX HEADER INCLUDE_DIR EIGEN_DIRS WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "core_header.cmake: -D${v}= is required")
  endif()
endforeach()
string(MAKE_C_IDENTIFIER "${HEADER}" _id)
set(_src "${WORK}/${_id}.cpp")
file(MAKE_DIRECTORY "${WORK}")
file(WRITE "${_src}" "#include <${HEADER}>\n#include <${HEADER}>  // include guard\nint main() { return 0; }\n")
set(_inc -I "${INCLUDE_DIR}")
foreach(d IN LISTS EIGEN_DIRS)
  list(APPEND _inc -isystem "${d}")
endforeach()
set(_flags -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror)

# One compiler run: -fsyntax-only parses the header, -H lists every file it includes on stderr
# (one line each: dots for the depth, a space, the path).
execute_process(COMMAND "${CXX}" ${_flags} ${_inc} -fsyntax-only -H "${_src}"
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${HEADER} does not compile alone with Eigen only "
                      "(-fno-exceptions -fno-rtti):\n${out}${err}")
endif()
string(REGEX MATCHALL "(^|\n)\\.+ [^\n]+" _lines "${err}")
set(_files)
foreach(l IN LISTS _lines)
  string(REGEX REPLACE "^\n?\\.+ " "" f "${l}")
  list(APPEND _files "${f}")
endforeach()
list(REMOVE_DUPLICATES _files)
list(LENGTH _files _count)
# The scan must see the header itself, or it is not reading the -H lines at all.
set(_self FALSE)
foreach(f IN LISTS _files)
  if(f MATCHES "/${HEADER}$")
    set(_self TRUE)
  endif()
endforeach()
if(NOT _self)
  message(FATAL_ERROR "the include list of ${HEADER} names ${_count} files but not the header "
                      "itself: the scan of -H output is broken")
endif()
set(_bad)
foreach(f IN LISTS _files)
  if(f MATCHES "/fcl/" OR f MATCHES "/(thread|mutex|shared_mutex|condition_variable|future|semaphore|stop_token|barrier|latch)$")
    list(APPEND _bad "${f}")
  endif()
endforeach()
if(_bad)
  string(REPLACE ";" "\n  " _bad "${_bad}")
  message(FATAL_ERROR "${HEADER} (iapf::core) reaches headers outside the core's dependencies:\n  ${_bad}")
endif()
message(STATUS "${HEADER}: compiles alone, ${_count} files, no FCL or threading header")
