# The solver library: no HTTP, no SQL. Sources are globbed so that each physical model can
# live in its own small file without touching the build.
file(GLOB_RECURSE LIQDEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(liqdem_core STATIC ${LIQDEM_CORE_SOURCES})
target_include_directories(liqdem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(liqdem_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
                      nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_include_directories(liqdem_core SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(liqdem_core PUBLIC ${HDF5_C_DEFINITIONS})
liqdem_warnings(liqdem_core)
