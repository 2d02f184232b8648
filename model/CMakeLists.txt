# The physics library: no files, no command line.
add_library(dem_model
  materials/materials.cpp
  particles/particles.cpp
  contact/registry.cpp
  walls/walls.cpp
  neighbours/neighbour_list.cpp
  bonds/bonds.cpp
  integrate/system.cpp
  experiments/impact.cpp
  experiments/shear_box.cpp
  experiments/load_train.cpp
  analysis/mohr_coulomb.cpp
  calibration/calibration.cpp
  diagnosis/diagnosis.cpp
)
target_include_directories(dem_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_model PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX GSL::gsl)

# Files and formats (TOML, JSON): kept apart from the physics.
add_library(dem_io
  io/toml_config.cpp
  io/impact_config.cpp
  io/parameters.cpp
  io/shear_config.cpp
  io/vtk.cpp
  io/state_codec.cpp
  io/measured_data.cpp
)
target_include_directories(dem_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_io PUBLIC dem_model tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
