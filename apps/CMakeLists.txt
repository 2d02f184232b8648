add_executable(shearbox shearbox.cpp commands/verify.cpp commands/impact.cpp)
target_include_directories(shearbox PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearbox PRIVATE dem_verification dem_io CLI11::CLI11)
set_target_properties(shearbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
