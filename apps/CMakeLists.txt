add_executable(shearbox shearbox.cpp)
target_link_libraries(shearbox PRIVATE dem_verification)
set_target_properties(shearbox PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
