# Runs `shearbox ARGS...` (ARGS separated by '|') in WORKDIR and requires exit status CODE with PATTERN
# in what it printed (stderr and stdout).
string(REPLACE "|" ";" args "${ARGS}")
if(NOT WORKDIR)
  set(WORKDIR ${CMAKE_CURRENT_BINARY_DIR})
endif()
file(MAKE_DIRECTORY ${WORKDIR})
execute_process(COMMAND ${SHEARBOX} ${args} WORKING_DIRECTORY ${WORKDIR} OUTPUT_VARIABLE out ERROR_VARIABLE err
                RESULT_VARIABLE rc TIMEOUT 60)
if(NOT rc STREQUAL "${CODE}")
  message(FATAL_ERROR "shearbox ${args}: exit status ${rc}, expected ${CODE}\n${err}${out}")
endif()
string(FIND "${err}${out}" "${PATTERN}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "shearbox ${args}: the message does not name '${PATTERN}':\n${err}${out}")
endif()
