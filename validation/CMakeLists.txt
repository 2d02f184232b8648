# Validation against the paper (label validation) and the golden shear-box regression (label regression).
add_executable(validation_tests
  test_mohr_coulomb_table2.cpp
  test_shear_physics.cpp
  test_regression.cpp
  test_checkpoint_integrity.cpp
  test_calibration.cpp
  test_calibration_steps.cpp
  test_calibration_synthetic.cpp
  test_diagnosis_twin.cpp
  test_diagnosis_closed_form.cpp
  test_preparation.cpp
  test_disk_face.cpp
  test_square_box.cpp
  test_test_step.cpp
  test_fast_protocol.cpp
  test_backend_codec.cpp
)
target_link_libraries(validation_tests PRIVATE dem_io dem_generated catch_main)
target_compile_definitions(validation_tests PRIVATE SHEARBOX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
include(Catch)
# COST: about the seconds a test took in a clean-clone CI run, so that `ctest -j2` starts the longest first.
discover_tests(validation_tests validation_cases "[validation]~[synthetic]~[twin]" validation medium)
# The fast protocol's equivalence gate (docs/benchmarks.md): minutes each, so in the nightly tier.
discover_tests(validation_tests protocol_equivalence_cases "[fast_protocol]" validation equivalence nightly)
discovered_test_cost(protocol_equivalence_cases "fast protocol: the paper's specimen at 400 and 600 N" 200)
discovered_test_cost(protocol_equivalence_cases "fast protocol: paired peaks and gradients on 24 packings of the reduced specimen" 150)
# The synthetic-truth calibration (docs/calibration.md): the longest validation test, on its own with its time limit.
add_test(NAME "calibration: synthetic truth recovered from DEM curves"
         COMMAND validation_tests "[synthetic]" --durations yes)
set_tests_properties("calibration: synthetic truth recovered from DEM curves" PROPERTIES
                     LABELS "validation;synthetic;nightly" TIMEOUT 3000 COST 1000)
# The twin experiments of the diagnosis: 25 draws with hidden effects on the twin specimen, eight base
# packings. The diagnosis is blocked on this gate: it passes on its seed, but of two more seeds one names a
# clean draw (1 of 5) and one fits 13 of 19 parameters within 20 % (pooled 42 of 54, gate 80 %), and the
# specimen that would meet it costs about five times the CI's share (docs/diagnosis.md, why the gate stays
# blocked), so it is not part of the default test set, unchanged, until it passes on any seed:
#   cmake -S . -B build -DSHEARBOX_BLOCKED_GATES=ON && ctest --test-dir build -L twin --output-on-failure
option(SHEARBOX_BLOCKED_GATES "Register the gated tests that do not pass yet (the diagnosis' twin experiments)" OFF)
if(SHEARBOX_BLOCKED_GATES)
  add_test(NAME "diagnose: twin experiments find the hidden effect"
           COMMAND validation_tests "[twin]" --durations yes)
  set_tests_properties("diagnose: twin experiments find the hidden effect" PROPERTIES
                       LABELS "validation;twin;nightly" TIMEOUT 3000)
endif()
# Studies: measurements run by hand, not tests (docs/diagnosis.md, detection limits).
add_executable(detection_limits studies/detection_limits.cpp)
target_link_libraries(detection_limits PRIVATE dem_io CLI11::CLI11)
target_compile_definitions(detection_limits PRIVATE SHEARBOX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
discover_tests(validation_tests regression_cases "[regression]" regression fast)
discovered_test_cost(regression_cases "golden shear-box time series" 100)
# Corrupt checkpoints and samples (docs/reliability.md): seconds, so also under the sanitizers.
discover_tests(validation_tests integrity_cases "[integrity]" regression reliability fast)
# (the longest test under the sanitizers: 339 s there, 18 s in the Release build)
discovered_test_cost(integrity_cases "the test runner prepares and shears through the backend that is set, as many at once as it has slots" 400)

# Reliability (docs/reliability.md): SIGKILL at a random moment (the seed is logged), SIGINT, then --resume:
# outputs bit-identical to an uninterrupted run, finished tests never recomputed.
add_test(NAME "series: killed or interrupted and resumed gives bit-identical results"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/kill_and_resume.sh $<TARGET_FILE:shearbox>
                 ${PROJECT_SOURCE_DIR}/data/golden/small.toml ${CMAKE_CURRENT_BINARY_DIR}/kill_and_resume)
set_tests_properties("series: killed or interrupted and resumed gives bit-identical results" PROPERTIES
                     LABELS "validation;reliability;medium" TIMEOUT 600)
add_test(NAME "calibrate: killed and resumed gives the same calibration"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/kill_and_resume_calibrate.sh $<TARGET_FILE:shearbox>
                 ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/kill_and_resume_calibrate)
set_tests_properties("calibrate: killed and resumed gives the same calibration" PROPERTIES
                     LABELS "validation;reliability;medium" TIMEOUT 900)

# A square box in laboratory units, end to end: synth, one kPa/mm file per stage, diagnose (docs/user-guide.md).
add_test(NAME "square box in lab units: synth, one file per stage, diagnose names the hidden effect"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/square_box_lab_units.sh $<TARGET_FILE:shearbox>
                 ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/scripts ${CMAKE_CURRENT_BINARY_DIR}/square_box_lab_units)
set_tests_properties("square box in lab units: synth, one file per stage, diagnose names the hidden effect" PROPERTIES
                     LABELS "validation;medium" TIMEOUT 900 COST 100)

# The MPI backend (docs/cluster.md): mpirun -n 3 gives the local run's bytes, for a series and a
# calibration, also after a worker rank is killed or the whole job is stopped and resumed.
if(TARGET dem_cluster AND MPIEXEC_EXECUTABLE)
  add_test(NAME "mpi: mpirun -n 3 gives the local run's bytes, also killed and resumed"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi_matches_local.sh $<TARGET_FILE:shearbox>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/mpi_matches_local)
  set_tests_properties("mpi: mpirun -n 3 gives the local run's bytes, also killed and resumed" PROPERTIES
                       LABELS "validation;mpi;medium" TIMEOUT 900 COST 150)
endif()

# Reliability, output folders: locks, refusal of non-empty folders, --overwrite through a staging
# folder (old results whole after a failed run), --sample settings, corrupt checkpoints.
add_test(NAME "series: output folders, saved samples and checkpoints are guarded"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_folder_guards.sh $<TARGET_FILE:shearbox>
                 ${PROJECT_SOURCE_DIR}/data/golden/small.toml ${CMAKE_CURRENT_BINARY_DIR}/run_folder_guards)
set_tests_properties("series: output folders, saved samples and checkpoints are guarded" PROPERTIES
                     LABELS "validation;reliability;medium" TIMEOUT 600)

# The gated comparison with the paper's Tables 2 and 3 (docs/validation.md, the paper configuration).
# In CI: the kept full run (validation/results/paper_config/) meets the gate and was made with today's
# default configuration. The full run itself (three packings, the full protocol: about 20 minutes on two
# cores) is registered with -DSHEARBOX_FULL_VALIDATION=ON; `ctest -L paper_gate` then runs both.
add_test(NAME "validation: the kept paper-configuration run meets the gate"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/paper_gate.sh $<TARGET_FILE:shearbox> ${PROJECT_SOURCE_DIR}
                 kept ${CMAKE_CURRENT_SOURCE_DIR}/results/paper_config)
set_tests_properties("validation: the kept paper-configuration run meets the gate" PROPERTIES
                     LABELS "validation;paper_gate;fast" TIMEOUT 60)
option(SHEARBOX_FULL_VALIDATION "Register the full paper-configuration series and its gate (about 20 minutes)" OFF)
if(SHEARBOX_FULL_VALIDATION)
  add_test(NAME "validation: the paper configuration meets the gate (full series, 3 packings)"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/paper_gate.sh $<TARGET_FILE:shearbox> ${PROJECT_SOURCE_DIR}
                   full ${CMAKE_CURRENT_BINARY_DIR}/paper_gate_full)
  set_tests_properties("validation: the paper configuration meets the gate (full series, 3 packings)" PROPERTIES
                       LABELS "validation;paper_gate;nightly" TIMEOUT 3600)
endif()
