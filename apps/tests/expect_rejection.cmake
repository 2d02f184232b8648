# Runs `shearbox COMMAND --set SET` (COMMAND defaults to impact) and requires a non-zero exit with
# PATTERN in the message.
if(NOT COMMAND)
  set(COMMAND impact)
endif()
execute_process(COMMAND ${SHEARBOX} ${COMMAND} --set ${SET} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "${COMMAND} --set ${SET} was accepted")
endif()
string(FIND "${err}" "${PATTERN}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${COMMAND} --set ${SET}: message does not name '${PATTERN}':\n${err}")
endif()
