# Runs `shearbox impact --set SET` and requires a non-zero exit with PATTERN in the message.
execute_process(COMMAND ${SHEARBOX} impact --set ${SET} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "--set ${SET} was accepted")
endif()
string(FIND "${err}" "${PATTERN}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "--set ${SET}: message does not name '${PATTERN}':\n${err}")
endif()
