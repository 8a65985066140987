# vantage::core — the algorithms: information map (paper Sec. III), view-planning problem
# pieces (Sec. IV), the cost-function graph and solver interface, trajectory metrics.
# Each module adds its sources from its own CMakeLists.txt (src/<module>/).
add_library(vantage_core STATIC)
add_library(vantage::core ALIAS vantage_core)
set_target_properties(vantage_core PROPERTIES EXPORT_NAME core OUTPUT_NAME vantage_core
                                              POSITION_INDEPENDENT_CODE ON)
vantage_target_options(vantage_core)

target_include_directories(vantage_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OctoMap is an implementation detail of the map (keys, .ot export): not in public headers.
target_link_libraries(vantage_core PUBLIC Eigen3::Eigen PRIVATE octomap octomath)

configure_file(include/vantage/common/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/vantage/common/version.h @ONLY)

add_subdirectory(src/common)
add_subdirectory(src/optim)
add_subdirectory(src/map)
add_subdirectory(src/metrics)
add_subdirectory(src/planning)
add_subdirectory(src/io)

install(TARGETS vantage_core EXPORT vantageTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
