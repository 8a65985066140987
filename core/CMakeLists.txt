# The algorithms, one library per module; each module adds its sources from src/<module>/.
# The links are the pipeline (docs/architecture.md), and tests/structure checks that the
# includes follow them:
#
#   vantage::common    Status/StatusOr, version                        (no vantage deps)
#   vantage::io        bounded line input, point files                 -> common
#   vantage::map       Fisher information, information map (Sec. III)  -> common
#   vantage::optim     cost graph, Solver interface                    -> common
#   vantage::planning  IGLOV problem pieces and planners (Sec. IV)     -> map, optim
#   vantage::metrics   trajectory I/O (TUM, KITTI, EuRoC, the base trajectory of `vantage plan`),
#                      association, APE/RPE                         -> common (io privately)
#   vantage::core      INTERFACE: all of the above
set(vantage_core_include ${CMAKE_CURRENT_SOURCE_DIR}/include)

vantage_module(common INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/common/)
target_include_directories(vantage_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
# Provenance (version, git SHA; cmake/GitVersion.cmake), regenerated at every build and once
# now, so that the header exists for the first build.
set(vantage_version_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/include/vantage/common/version.h.in
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/include/vantage/common/version.h
    -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${vantage_version_args}
                -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake)
add_custom_target(vantage_version_header
  COMMAND ${CMAKE_COMMAND} ${vantage_version_args} -P ${PROJECT_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/include/vantage/common/version.h
  COMMENT "Provenance: git SHA" VERBATIM)
add_dependencies(vantage_common vantage_version_header)

vantage_module(io INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/io/)
target_link_libraries(vantage_io PUBLIC vantage::common Eigen3::Eigen)

vantage_module(map INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/map/)
# OctoMap is an implementation detail of the map (keys, .ot export): not in public headers.
target_link_libraries(vantage_map PUBLIC vantage::common Eigen3::Eigen PRIVATE octomap octomath)

vantage_module(optim INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/optim/)
target_link_libraries(vantage_optim PUBLIC vantage::common Eigen3::Eigen)

vantage_module(planning INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/planning/)
target_link_libraries(vantage_planning PUBLIC vantage::map vantage::optim vantage::common
                                              Eigen3::Eigen)

vantage_module(metrics INCLUDE_ROOT ${vantage_core_include} HEADERS vantage/metrics/)
target_link_libraries(vantage_metrics PUBLIC vantage::common Eigen3::Eigen PRIVATE vantage::io)

vantage_module(core INTERFACE)
target_link_libraries(vantage_core INTERFACE vantage::common vantage::io vantage::map
                                             vantage::optim vantage::planning vantage::metrics)

add_subdirectory(src/common)
add_subdirectory(src/optim)
add_subdirectory(src/map)
add_subdirectory(src/metrics)
add_subdirectory(src/planning)
add_subdirectory(src/io)

install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
