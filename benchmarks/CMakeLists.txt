# Google Benchmark suite (not part of the test run except a short smoke, label benchmark-smoke).
find_package(benchmark REQUIRED)
add_executable(dem_benchmarks bench_kernels.cpp bench_steps.cpp bench_machine.cpp)
target_link_libraries(dem_benchmarks PRIVATE dem_rig benchmark::benchmark benchmark::benchmark_main)
set_target_properties(dem_benchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The smoke run: every kernel and the small whole-step workloads once, briefly; no timing is asserted.
add_test(NAME benchmarks.smoke
  COMMAND dem_benchmarks "--benchmark_filter=^BM_(Contact|Bond|Neighbour|DenseStep/1000/)" --benchmark_min_time=0.01)
set_tests_properties(benchmarks.smoke PROPERTIES LABELS "benchmark-smoke;medium")

# The peer race (benchmarks/peers/race.sh): our side, reading and writing LAMMPS data files.
add_executable(race_ours peers/race_ours.cpp)
target_link_libraries(race_ours PRIVATE dem_rig nlohmann_json::nlohmann_json)
set_target_properties(race_ours PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
