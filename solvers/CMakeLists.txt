# vantage::solvers — implementations of vantage::Solver (core/include/vantage/optim/solver.h)
# and the name-based registry that YAML configs use. Adding a solver: one source file here
# plus one registry line.
add_library(vantage_solvers STATIC)
add_library(vantage::solvers ALIAS vantage_solvers)
set_target_properties(vantage_solvers PROPERTIES EXPORT_NAME solvers OUTPUT_NAME vantage_solvers
                                                 POSITION_INDEPENDENT_CODE ON)
vantage_target_options(vantage_solvers)
target_include_directories(vantage_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vantage_solvers PUBLIC vantage::core PRIVATE Ceres::ceres NLopt::nlopt)
target_sources(vantage_solvers PRIVATE src/logging.cpp)
include(src/sources.cmake)

install(TARGETS vantage_solvers EXPORT vantageTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
