# Validation against the paper (label validation) and the golden shear-box regression (label regression).
add_executable(validation_tests
  main.cpp
  test_mohr_coulomb_table2.cpp
  test_shear_physics.cpp
  test_regression.cpp
)
target_link_libraries(validation_tests PRIVATE dem_io Catch2::Catch2)
target_include_directories(validation_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_compile_definitions(validation_tests PRIVATE SHEARBOX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(Catch)
catch_discover_tests(validation_tests TEST_SPEC "[validation]" PROPERTIES LABELS validation)
catch_discover_tests(validation_tests TEST_SPEC "[regression]" PROPERTIES LABELS regression)
