add_executable(shearbox shearbox.cpp commands/verify.cpp commands/impact.cpp commands/series.cpp commands/calibrate.cpp commands/synth.cpp
               commands/diagnose.cpp)
target_include_directories(shearbox PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearbox PRIVATE dem_verification dem_io CLI11::CLI11)
set_target_properties(shearbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Command-line contract checks (label verification).
add_test(NAME cli.verify_json
  COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/verify_json.cmake)
add_test(NAME cli.impact_defaults COMMAND shearbox impact)
set_tests_properties(cli.impact_defaults PROPERTIES
  PASS_REGULAR_EXPRESSION "\"contact_duration_s\".*\"max_normal_force_N\".*\"rebound_angle_deg\".*\"restitution_normal\".*\"restitution_tangential\".*\"steps_per_contact\"")
add_test(NAME cli.impact_config_file COMMAND shearbox impact --config ${CMAKE_CURRENT_SOURCE_DIR}/tests/impact_wall.toml)
set_tests_properties(cli.impact_config_file PROPERTIES PASS_REGULAR_EXPRESSION "\"target\": \"wall\"")
# add_rejection_tests(COMMAND PREFIX "name|key=value|pattern" ...): `shearbox COMMAND --set key=value`
# must exit non-zero with `pattern` in its message.
function(add_rejection_tests command prefix)
  foreach(bad IN LISTS ARGN)
    string(REPLACE "|" ";" parts "${bad}")
    list(GET parts 0 name)
    list(GET parts 1 set)
    list(GET parts 2 pattern)
    add_test(NAME cli.${prefix}_${name}
      COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> -DCOMMAND=${command} -DSET=${set}
              -DPATTERN=${pattern} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/expect_rejection.cmake)
  endforeach()
endfunction()

add_rejection_tests(impact impact_message
    "radius|impact.body1.radius=-0.01|impact.body1.radius"
    "density|impact.body1.density=0|impact.body1.density"
    "restitution|impact.contact.restitution=1.5|impact.contact.restitution"
    "poisson|impact.body1.poisson_ratio=0.5|impact.body1.poisson_ratio"
    "friction|impact.contact.friction=-0.2|impact.contact.friction"
    "dt|impact.dt=1e-4|Rayleigh"
    "unknown_key|impact.body1.colour=1|unknown key"
    "law|impact.contact.law=nope|allowed: hertz_mindlin")
# The shear-box configuration: errors before any long computation (shearbox check validates only).
add_test(NAME cli.check_defaults COMMAND shearbox check)
set_tests_properties(cli.check_defaults PROPERTIES PASS_REGULAR_EXPRESSION "dt / T_R +0.059")
add_test(NAME cli.config_dump_roundtrip
  COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/config_roundtrip.cmake)
add_rejection_tests(check check_rejects
    "box_too_small|particles.radius_max=0.02|particles.radius_max"
    "shear_beyond_rims|protocol.shear_distance=0.015|rim_width"
    "load_too_big|series.normal_loads=[200,400,60000]|more than the disk can apply"
    "unknown_key|protocol.shear_sped=1|unknown key 'protocol.shear_sped'"
    "wrong_type|protocol.dt=\"fast\"|protocol.dt"
    "dt_too_large|protocol.dt=1e-4|Rayleigh"
    "bad_stage|bonds.stage=before|after_settling"
    "negative_load|series.normal_loads=[-200]|series.normal_loads"
    "overlap_guard|protocol.max_overlap_fraction=3|protocol.max_overlap_fraction")
add_test(NAME cli.unknown_option COMMAND shearbox verify --no-such-option)
set_tests_properties(cli.unknown_option PROPERTIES WILL_FAIL TRUE)
get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES LABELS verification)

# `shearbox calibrate` refuses bad measured files before any simulation, naming the line and the problem.
foreach(bad "missing_value|:3: 1 value\\(s\\), the header has 2 columns" "one_load|:[0-9]+: 1 normal load\\(s\\)"
            "negative_force|:2: column peak_shear_force_N is -179.03; it may not be negative"
            "non_numeric|:2: column peak_shear_force_N is 'abc', not a finite number"
            "loads_decreasing|:3: normal_load_N 200 does not increase" "missing_column_header|:1: the header is")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 pattern)
  add_test(NAME cli.calibrate_rejects_${name}
    COMMAND shearbox calibrate --measured ${PROJECT_SOURCE_DIR}/verification/corpus/measured/${name}.csv)
  set_tests_properties(cli.calibrate_rejects_${name} PROPERTIES LABELS validation
                       PASS_REGULAR_EXPRESSION "${name}.csv${pattern}")
endforeach()
