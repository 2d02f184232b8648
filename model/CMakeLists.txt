# The library in layers, bottom up; each target links only the layers below it, and the test
# `layers.includes` (scripts/check_layers.py) fails if a file includes a header of a higher layer.
#   dem_core       the physics: materials, particles, contact laws, walls, neighbours, bonds, integrator
#   dem_rig        experiments over the core: the two-body impact, the shear box, the load train, workloads
#   dem_workflows  what is computed from many tests: the test runner, the 1-D solvers, peaks and Mohr-Coulomb,
#                  calibration, diagnosis (GSL)
#   dem_io         files and formats: the parameter table, TOML, CSV, JSON, VTK, checkpoints, the journal
#   dem_runs       run folders: locks and staging, the series with its checkpoints, outputs and figures
#   dem_cluster    (with MPI) the tests of any workflow run by the other ranks of an MPI job
# No file format and no command line below dem_io; no command line anywhere in model/.
add_library(dem_core
  materials/materials.cpp
  particles/particles.cpp
  contact/registry.cpp
  contact/contact_kernel.cpp
  contact/contact_kernel_sse2.cpp
  contact/contact_kernel_avx2.cpp
  contact/contact_kernel_avx512.cpp
  walls/walls.cpp
  neighbours/neighbour_list.cpp
  bonds/bonds.cpp
  bonds/bond_kernel.cpp
  bonds/bond_kernel_sse2.cpp
  bonds/bond_kernel_avx2.cpp
  bonds/bond_kernel_avx512.cpp
  integrate/system.cpp
)
target_include_directories(dem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# xsimd's headers only: Debian's xsimd target also asks to link "xtl", a library the kernels do not use.
target_include_directories(dem_core PRIVATE ${xsimd_INCLUDE_DIRS})
# One bond kernel and one contact kernel per instruction set, each compiled for it alone and chosen at run
# time by what the processor supports (bonds/bond_kernel.cpp, contact/contact_kernel.cpp). The whole build has -ffp-contract=off (no fused multiply-add),
# so every kernel rounds as the scalar law does; the test kernels.isolated checks that no other code of the
# binaries came out with instructions beyond the baseline (e.g. an inline function the linker took from a kernel).
if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  message(FATAL_ERROR "the SIMD kernels (model/bonds/bond_kernel_*.cpp, model/contact/contact_kernel_*.cpp) are written for x86-64, not ${CMAKE_SYSTEM_PROCESSOR}")
endif()
set_source_files_properties(bonds/bond_kernel_avx2.cpp contact/contact_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
# GCC 12's own _mm512_sqrt_pd trips -W(maybe-)uninitialized: its operand _mm512_undefined_pd is meant so.
set_source_files_properties(bonds/bond_kernel_avx512.cpp contact/contact_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-Wno-uninitialized;-Wno-maybe-uninitialized")

add_library(dem_rig
  experiments/impact.cpp
  experiments/shear_box.cpp
  experiments/load_train.cpp
  experiments/workloads.cpp
)
target_link_libraries(dem_rig PUBLIC dem_core)

add_library(dem_workflows
  runner/test_runner.cpp
  numerics/solvers.cpp
  analysis/mohr_coulomb.cpp
  analysis/series_peaks.cpp
  calibration/calibration.cpp
  calibration/steps.cpp
  diagnosis/diagnosis.cpp
)
target_link_libraries(dem_workflows PUBLIC dem_rig GSL::gsl)

add_library(dem_io
  io/toml_config.cpp
  io/impact_config.cpp
  io/parameters.cpp
  io/shear_config.cpp
  io/vtk.cpp
  io/state_codec.cpp
  io/measured_data.cpp
  io/lammps_data.cpp
)
target_link_libraries(dem_io PUBLIC dem_workflows tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)

if(NOT SHEARBOX_FUZZ)  # the fuzz build has the input readers only
  add_library(dem_runs
    runs/run_folder.cpp
    runs/gnuplot.cpp
    runs/series.cpp
    runs/calibration_run.cpp
    runs/diagnosis_run.cpp
    runs/export.cpp
  )
  target_link_libraries(dem_runs PUBLIC dem_io PRIVATE dem_generated)
  add_dependencies(dem_runs dem_version_header)
endif()

if(MPI_CXX_FOUND AND NOT SHEARBOX_FUZZ)
  add_library(dem_cluster cluster/mpi_backend.cpp)
  target_link_libraries(dem_cluster PUBLIC dem_io MPI::MPI_CXX)
  target_compile_definitions(dem_cluster PUBLIC SHEARBOX_HAVE_MPI)
endif()
