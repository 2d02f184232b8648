add_executable(shearbox shearbox.cpp commands/verify.cpp commands/impact.cpp commands/series.cpp commands/calibrate.cpp commands/synth.cpp
               commands/diagnose.cpp commands/export.cpp)
target_include_directories(shearbox PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearbox PRIVATE dem_verification dem_runs dem_generated CLI11::CLI11)
add_dependencies(shearbox dem_version_header)
if(TARGET dem_cluster)
  target_link_libraries(shearbox PRIVATE dem_cluster)
endif()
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
    set_tests_properties(cli.${prefix}_${name} PROPERTIES LABELS "verification;fast")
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
    "test_dt_too_large|protocol.test_dt=1e-4|protocol.test_dt"
    "bad_stage|bonds.stage=before|after_settling"
    "negative_load|series.normal_loads=[-200]|series.normal_loads"
    "overlap_guard|protocol.max_overlap_fraction=3|protocol.max_overlap_fraction")
add_test(NAME cli.unknown_option COMMAND shearbox verify --no-such-option)
set_tests_properties(cli.unknown_option PROPERTIES WILL_FAIL TRUE)
get_property(cli_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${cli_tests} PROPERTIES LABELS "verification;fast")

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
  set_tests_properties(cli.calibrate_rejects_${name} PROPERTIES LABELS "validation;fast"
                       PASS_REGULAR_EXPRESSION "${name}.csv${pattern}")
endforeach()

# Reliability (docs/reliability.md): every failure found by a hostile user's session exits with the
# documented status and a message naming the key, option or file, before any work.
# add_exit_tests(PREFIX "name|code|pattern|arg1|arg2..." ...): `shearbox arg1 arg2 ...` must exit with
# `code` and print `pattern`. @D@ stands for the data folder, @F@ for the test fixtures.
function(add_exit_tests prefix)
  foreach(case IN LISTS ARGN)
    string(REPLACE "@D@" "${PROJECT_SOURCE_DIR}/data" case "${case}")
    string(REPLACE "@F@" "${CMAKE_CURRENT_SOURCE_DIR}/tests/fixtures" case "${case}")
    string(REPLACE "|" ";" parts "${case}")
    list(POP_FRONT parts name code pattern)
    string(REPLACE ";" "|" args "${parts}")
    add_test(NAME cli.${prefix}_${name}
      COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> "-DARGS=${args}" -DCODE=${code} "-DPATTERN=${pattern}"
              -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/exit_tests/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/expect_exit.cmake)
    set_tests_properties(cli.${prefix}_${name} PROPERTIES LABELS "verification;reliability;fast")
  endforeach()
endfunction()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/exit_tests/a_file "not a folder\n")
add_exit_tests(refuses
    "out_is_a_file|2|is a file, not a folder|series|--config|@D@/golden/small.toml|--out|${CMAKE_CURRENT_BINARY_DIR}/exit_tests/a_file"
    "out_not_creatable|2|cannot create the folder|series|--config|@D@/golden/small.toml|--out|/proc/shearbox-test/run"
    "config_is_a_directory|2|is a directory, not a TOML file|series|--config|@D@|--out|unused"
    "seeds_zero|2|--seeds: Value 0 not in range|series|--seeds|0|--out|unused"
    "export_not_a_packing|2|is neither a saved sample nor a shear-test checkpoint|export|@D@/golden/small.toml|--csv|unused.csv"
    "export_no_output|2|give --lammps FILE.data, --csv FILE.csv or both|export|@D@/golden/small.toml"
    "synth_load_beyond_rig|2|more than the disk can apply|synth|--loads|1e9|--out|s.csv"
    "calibrate_out_is_a_file|2|is a file, not a folder|calibrate|--measured|@D@/golden/small_peaks.csv|--config|@D@/golden/small.toml|--out|${CMAKE_CURRENT_BINARY_DIR}/exit_tests/a_file"
    "calibrate_mistyped_command_json|2|\"packings\" is \"two\"|calibrate|--resume|@F@/calibrate_bad_command"
    "calibrate_fit_load_not_in_file|2|--fit-load 75.0 is not a load of|calibrate|--measured|@D@/golden/small_peaks.csv|--config|@D@/golden/small.toml|--fit|one_load|--fit-load|75"
    "calibrate_curves_in_mm|2|is the file in millimetres?|calibrate|--measured|@F@/curves_in_mm.csv|--config|@D@/golden/small.toml"
    "calibrate_load_beyond_rig|2|load_beyond_rig.csv: normal_load_N: 5e+06 N is more than the disk can apply|calibrate|--measured|@F@/load_beyond_rig.csv|--config|@D@/golden/small.toml"
    "calibrate_friction_tolerance_out_of_range|2|--friction-tolerance: Value 50 not in range|calibrate|--measured|@D@/golden/small_peaks.csv|--friction-tolerance|50"
    "calibrate_protocol_not_allowed|2|--protocol: slow not in {paper,fast}|calibrate|--measured|@D@/golden/small_peaks.csv|--protocol|slow"
    "diagnose_json_is_a_folder|2|give the name of the JSON file|diagnose|--measured|${PROJECT_SOURCE_DIR}/verification/corpus/measured/ok_curves.csv|--json|${CMAKE_CURRENT_BINARY_DIR}"
    "diagnose_curves_in_mm|2|is the file in millimetres?|diagnose|--measured|@F@/curves_in_mm.csv|--config|@D@/golden/small.toml|--json|d.json"
    "diagnose_check_of_one_load_read|2|--packings 1 is not allowed|diagnose|--measured|${PROJECT_SOURCE_DIR}/verification/corpus/measured/ok_curves.csv|--check|${PROJECT_SOURCE_DIR}/verification/corpus/measured/one_load_curve.csv|--json|d.json|--packings|1"
    "diagnose_protocol_not_allowed|2|--protocol: slow not in {paper,fast}|diagnose|--measured|${PROJECT_SOURCE_DIR}/verification/corpus/measured/ok_curves.csv|--json|d.json|--protocol|slow"
    "diagnose_threshold_positive|2|--threshold 5 is not allowed: a delta_BIC from -100 to -2|diagnose|--measured|${PROJECT_SOURCE_DIR}/verification/corpus/measured/ok_curves.csv|--json|d.json|--threshold|5"
    "size_guard|2|the guard refuses more than|check|@F@/huge_rig.toml"
    "size_guard_forced|0|expected particles|check|@F@/huge_rig.toml|--force"
    "impact_overlapping_spheres|2|the bodies must start apart|impact|--set|impact.body1.position=[0.0,0.0,0.005]"
    "impact_overlapping_wall|2|impact.body1.position[2]|impact|--set|impact.target=wall|--set|impact.body1.position=[0.0,0.0,0.005]")
# Every key is checked for finiteness and range as it is read (the parameter table), before any work.
add_rejection_tests(check check_rejects
    "ramp_negative|protocol.load_ramp_time=-1|protocol.load_ramp_time"
    "hold_nan|protocol.load_hold_time=nan|protocol.load_hold_time"
    "settle_time_inf|protocol.settle_time_max=inf|protocol.settle_time_max"
    "settle_speed_zero|protocol.settle_speed=0|protocol.settle_speed"
    "settle_damping_negative|protocol.settle_damping=-1|protocol.settle_damping"
    "settle_damping_time_inf|protocol.settle_damping_time_max=inf|protocol.settle_damping_time_max"
    "box_radius_inf|geometry.box_radius=inf|geometry.box_radius"
    "box_radius_huge|geometry.box_radius=1e6|geometry.box_radius = 1e+06 is not allowed"
    "density_inf|material.density=inf|material.density"
    "friction_inf|contact.friction_particle=inf|contact.friction_particle"
    "friction_wall_inf|contact.friction_wall=inf|contact.friction_wall"
    "bond_radius_inf|bonds.radius=inf|bonds.radius"
    "bond_strength_inf|bonds.shear_strength=inf|bonds.shear_strength"
    "bond_normal_strength_inf|bonds.normal_strength=inf|bonds.normal_strength"
    "bond_normal_stiffness_inf|bonds.normal_stiffness=inf|bonds.normal_stiffness"
    "bond_shear_stiffness_nan|bonds.shear_stiffness=nan|bonds.shear_stiffness"
    "disk_mass_inf|protocol.disk_mass=inf|protocol.disk_mass"
    "shear_speed_inf|protocol.shear_speed=inf|protocol.shear_speed"
    "record_interval_inf|protocol.record_interval=inf|protocol.record_interval"
    "peak_window_beyond_records|series.peak_window=1000|series.peak_window = 1000 is not allowed: the shear makes only"
    "poisson_minus_one|material.poisson_ratio=-1|material.poisson_ratio"
    "bonds_enabled_two|bonds.enabled=2|bonds.enabled = 2 is not allowed: expected true or false"
    "duplicate_loads|series.normal_loads=[200,400,400]|appears twice")
# The configuration reference in docs/ is the one `shearbox config --reference` generates.
add_test(NAME cli.configuration_reference_up_to_date
  COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> -DDOC=${PROJECT_SOURCE_DIR}/docs/configuration.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/reference_up_to_date.cmake)
set_tests_properties(cli.configuration_reference_up_to_date PROPERTIES LABELS "verification;fast")
# The verification table in docs/ is the catalogue's own output (label docs: the sanitizer build,
# whose round-off may differ in the last digits, does not run it).
add_test(NAME docs.verification_table_up_to_date
  COMMAND ${CMAKE_COMMAND} -DSHEARBOX=$<TARGET_FILE:shearbox> -DPLUGIN=$<TARGET_FILE:example_law>
          -DDOC=${PROJECT_SOURCE_DIR}/docs/verification.md -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/verification_table_up_to_date.cmake)
set_tests_properties(docs.verification_table_up_to_date PROPERTIES LABELS "docs;fast")

# The ParaView output read back by VTK's own reader (python3-vtk9): binary appended zlib arrays,
# particles, bonds and walls as three time series (docs/user-guide.md, ParaView). The interpreter is
# the one that has Debian's VTK module (an interpreter of its own, e.g. pyenv's, may come first on PATH).
set(vtk_python /usr/bin/python3)
foreach(candidate python3 /usr/bin/python3)
  execute_process(COMMAND ${candidate} -c "import vtkmodules.vtkIOXML" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(vtk_python ${candidate})
    break()
  endif()
endforeach()
add_test(NAME cli.vtk_output_read_by_vtk
  COMMAND ${vtk_python} ${CMAKE_CURRENT_SOURCE_DIR}/tests/vtk_reader_test.py $<TARGET_FILE:shearbox>
          ${PROJECT_SOURCE_DIR}/data/golden/small.toml ${CMAKE_CURRENT_BINARY_DIR}/vtk_reader)
set_tests_properties(cli.vtk_output_read_by_vtk PROPERTIES LABELS "verification;fast" TIMEOUT 900 COST 100)  # minutes under the sanitizers

# A packing taken to LAMMPS: `shearbox export` read by Debian's `lmp` (read_data), dumped back and
# compared atom by atom with the exported CSV (docs/user-guide.md, packings in and out).
add_test(NAME cli.export_read_by_lammps
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/lammps_read_test.py $<TARGET_FILE:shearbox>
          ${PROJECT_SOURCE_DIR}/data/golden/small.toml ${CMAKE_CURRENT_BINARY_DIR}/lammps_read)
set_tests_properties(cli.export_read_by_lammps PROPERTIES LABELS "verification;fast" TIMEOUT 900 COST 100)

# The Python module and its pytest suite (docs/python.md).
option(SHEARBOX_PYTHON "Build the Python module (needs pybind11-dev and python3-dev)" ON)
if(SHEARBOX_PYTHON)
  add_subdirectory(python)
endif()
