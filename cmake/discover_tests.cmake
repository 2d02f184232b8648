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

# discovered_test_cost(LIST NAME COST): the COST of the discovered test NAME of LIST. With several
# tests at a time (`ctest -j`), CTest starts the costliest first; on a clean build it has no measured
# times, so the longest tests are given theirs, lest one of them start last and run alone at the end.
# A NAME the discovery no longer finds is a warning at test time.
function(discovered_test_cost list name cost)
  file(APPEND "${CMAKE_CURRENT_BINARY_DIR}/${list}_labels.cmake"
       "list(FIND ${list} \"${name}\" found)\nif(found GREATER -1)\n  set_tests_properties(\"${name}\" PROPERTIES COST ${cost})\n"
       "else()\n  message(WARNING \"discovered_test_cost: no test named '${name}' in ${list}\")\nendif()\n")
endfunction()
