# `shearbox config --dump` writes a file that `shearbox check` accepts as it is.
execute_process(COMMAND ${SHEARBOX} config --dump OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/dumped.toml RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "config --dump failed")
endif()
execute_process(COMMAND ${SHEARBOX} check ${CMAKE_CURRENT_BINARY_DIR}/dumped.toml RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check rejected the dumped default config:\n${out}")
endif()
