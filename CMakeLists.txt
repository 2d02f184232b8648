cmake_minimum_required(VERSION 3.25)
project(shearbox_dem VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the physics tests run many thousands of steps.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Results must not depend on contraction choices the compiler makes per build:
# no -ffast-math, and no fused multiply-add contraction, so that 1 and 2 threads agree bit for bit.
# -fno-math-errno only lets sqrt be one instruction (no errno path); it changes no result.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
# The libraries are linked into the Python module too (apps/python), so they are position independent;
# -fno-semantic-interposition keeps GCC inlining across functions of a library as it does without -fPIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(GSL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoints and saved samples
find_package(xsimd 8 REQUIRED)  # the SIMD bond kernels
# Ensembles of shear tests over MPI (docs/cluster.md); without an MPI library everything works as before.
option(SHEARBOX_MPI "Run shear tests over MPI when launched by mpirun (needs libopenmpi-dev)" ON)
if(SHEARBOX_MPI AND NOT SHEARBOX_FUZZ)
  find_package(MPI COMPONENTS CXX)
endif()

enable_testing()

# Fuzzing (scripts/fuzz.sh, preset "fuzz"): clang's libFuzzer with ASan + UBSan over the input readers.
option(SHEARBOX_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
if(SHEARBOX_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(model)
  add_subdirectory(verification/fuzz)
  return()
endif()

include(cmake/generated_headers.cmake)
include(cmake/discover_tests.cmake)
add_subdirectory(model)
add_subdirectory(verification)
add_subdirectory(apps)
add_subdirectory(validation)
add_subdirectory(benchmarks)
