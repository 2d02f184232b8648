# libFuzzer targets (configured only with SHEARBOX_FUZZ=ON; see scripts/fuzz.sh).
foreach(target fuzz_config fuzz_measured)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE dem_io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
