# discover_tests(TARGET LIST SPEC LABELS...): Catch2's catch_discover_tests for the test cases of
# TARGET matching SPEC (empty: all), each test labelled with every one of LABELS. catch_discover_tests
# cannot give a test more than one label (its PROPERTIES lose the list's separators), so the labels
# are set by a file CTest reads after the discovered tests, over the list LIST the discovery fills.
function(discover_tests target list spec)
  catch_discover_tests(${target} TEST_SPEC "${spec}" TEST_LIST ${list})
  set(file "${CMAKE_CURRENT_BINARY_DIR}/${list}_labels.cmake")
  file(WRITE "${file}" "foreach(t IN LISTS ${list})\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARGN}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${file}")
endfunction()
