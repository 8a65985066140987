cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Active view planning of a gimbal camera for visual SLAM")

# Release by default: this is numerical research code and timings matter.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VANTAGE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(VANTAGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VANTAGE_TSAN "Build with ThreadSanitizer (scripts/run_tests.sh builds only vantage_sweep_tests so)" OFF)
option(VANTAGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VANTAGE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

include(GNUInstallDirs)
include(cmake/VantageTargetOptions.cmake)
include(cmake/VantageModules.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# Image-level sensing (issue 14): Embree ray casting, OpenCV ORB (imgcodecs: tests only) and
# libpng for the TUM RGB-D export.
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d imgcodecs)
find_package(PNG REQUIRED)

# Module targets (docs/architecture.md). Arrows are links; a module sees only what it links,
# and tests/structure (ctest module_dependencies) fails on an include that breaks this:
#
#   common <- io <- metrics            (metrics links io privately)
#   common <- map <-+
#   common <- optim <- planning        (planning -> map, optim)
#            optim <- solvers
#   common <- config <- sim            (sim -> frame; config privately)
#            frame <- slam             (the SLAM never sees the simulator)
#   core (INTERFACE: common io map optim planning metrics), solvers, sim, slam, config <- runner
#   experiments (INTERFACE: config frame sim slam runner) <- the vantage CLI
add_subdirectory(core)
add_subdirectory(solvers)
add_subdirectory(experiments)
vantage_write_module_graph(${PROJECT_BINARY_DIR}/vantage_module_graph.cmake)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VANTAGE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---- install / export: find_package(vantage) ---------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT vantageTargets
        NAMESPACE vantage::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file(cmake/vantageConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
