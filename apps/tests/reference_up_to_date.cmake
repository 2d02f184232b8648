# docs/configuration.md must be what `shearbox config --reference` prints (regenerate it with
# ./build/shearbox config --reference > docs/configuration.md).
execute_process(COMMAND ${SHEARBOX} config --reference OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "config --reference failed")
endif()
file(READ ${DOC} kept)
if(NOT generated STREQUAL kept)
  message(FATAL_ERROR "${DOC} is out of date: regenerate it with `./build/shearbox config --reference > ${DOC}`")
endif()
