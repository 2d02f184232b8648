# The verification catalogue (a library: the tests and `shearbox verify` both run it).
add_library(dem_verification
  catalogue/catalogue.cpp
  catalogue/contact_cases.cpp
  catalogue/law_cases.cpp
  catalogue/integrator_cases.cpp
  catalogue/system_cases.cpp
  catalogue/bond_cases.cpp
  catalogue/report.cpp
  peers/peers.cpp
  plugins/plugin_loader.cpp
)
target_include_directories(dem_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_verification PUBLIC dem_rig PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# Catch2's main, compiled once for both test executables (Catch2 v2 is a single header: its runner is
# the costliest translation unit of the sanitizer build).
add_library(catch_main STATIC tests/main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

add_executable(verification_tests
  tests/test_catalogue.cpp
  tests/test_units.cpp
  tests/test_history_and_impact.cpp
  tests/test_walls.cpp
  tests/test_guards.cpp
  tests/test_vtk.cpp
  tests/test_corpus.cpp
  tests/test_curve_parts.cpp
  tests/test_vec.cpp
  tests/test_config_table.cpp
  tests/test_threads.cpp
  tests/test_extensions.cpp
  tests/test_porosity.cpp
  tests/test_composed_laws.cpp
  tests/test_fast_protocol.cpp
  tests/test_bond_kernels.cpp
  tests/test_contact_kernels.cpp
)
target_link_libraries(verification_tests PRIVATE dem_verification dem_io catch_main ZLIB::ZLIB)
target_include_directories(verification_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(verification_tests PRIVATE SHEARBOX_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")

include(Catch)
discover_tests(verification_tests verification_cases "" verification fast)

# The layers of model/CMakeLists.txt: no file includes a header of a higher layer.
add_test(NAME layers.includes COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.includes PROPERTIES LABELS "verification;fast")

# The mutation score of the catalogue (scripts/mutation.py, docs/verification.md): the fast test checks
# that every mutant still applies to this tree; the score itself rebuilds `shearbox` once per mutant
# (about 50 min on two cores), so it is registered only on request: cmake -DSHEARBOX_MUTATION=ON, then
# ctest -L mutation.
add_test(NAME mutation.mutants_apply COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/mutation.py --check)
set_tests_properties(mutation.mutants_apply PROPERTIES LABELS "verification;fast")
option(SHEARBOX_MUTATION "Register the mutation-score test (label mutation; rebuilds shearbox once per mutant)" OFF)
if(SHEARBOX_MUTATION)
  set(mutation_dir ${CMAKE_BINARY_DIR}/mutation)
  add_test(NAME mutation.catalogue
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/mutation.py --work ${mutation_dir}
                   --report ${mutation_dir}/report.md --json ${mutation_dir}/report.json)
  set_tests_properties(mutation.catalogue PROPERTIES LABELS "verification;mutation" TIMEOUT 10800)
endif()

# Peer codes through the same catalogue (verification/peers, docs/verification.md): which two-body cases
# Debian's LIGGGHTS and LAMMPS pass must match the stored expectation, so that a change in a peer's
# behaviour (or in the catalogue) fails; `shearbox verify --peer P --expectation` rewrites the file.
foreach(peer lammps liggghts)
  add_test(NAME peers.${peer}
           COMMAND $<TARGET_FILE:shearbox> verify --peer ${peer} --expect ${CMAKE_CURRENT_SOURCE_DIR}/peers/${peer}.expected)
  set_tests_properties(peers.${peer} PROPERTIES LABELS "peers;medium")
endforeach()

# The example contact-law plug-in (docs/add-a-contact-law.md): built against the C ABI header alone and
# verified through the whole catalogue like a registered law.
add_library(example_law MODULE plugins/example_law.cpp)
target_include_directories(example_law PRIVATE ${PROJECT_SOURCE_DIR}/model)
set_target_properties(example_law PROPERTIES PREFIX "lib")
add_test(NAME plugin.example_law COMMAND $<TARGET_FILE:shearbox> verify --plugin $<TARGET_FILE:example_law>)
set_tests_properties(plugin.example_law PROPERTIES LABELS "verification;fast")

# The SIMD bond and contact kernels, each compiled for its own instruction set, are the only code of the binaries
# that uses instructions beyond x86-64's baseline (scripts/check_kernel_isolation.py, model/CMakeLists.txt).
add_test(NAME kernels.isolated
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_kernel_isolation.py
                 $<TARGET_FILE:shearbox> $<TARGET_FILE:verification_tests> $<TARGET_FILE:validation_tests>)
set_tests_properties(kernels.isolated PROPERTIES LABELS "verification;fast")
