# The closed loop around the core, one library per part (sources in src/sources.cmake), and
# the `vantage` command-line tool (cli/). The SLAM never sees the simulator: the two meet
# only in the Frame (frame.h) and in the runner.
#
#   vantage::config       layered YAML configuration, YAML loader/source  -> common
#   vantage::frame        INTERFACE: the camera -> SLAM measurement types (frame.h)
#   vantage::sim          world, robot, gimbal, camera simulator          -> frame, common (config privately)
#   vantage::slam         the RGB-D SLAM estimator                        -> frame, common
#   vantage::runner       experiments, sweeps, results, evaluations       -> core, solvers, sim, slam, config
#   vantage::experiments  INTERFACE: all of the above
set(vantage_experiments_include ${CMAKE_CURRENT_SOURCE_DIR}/include)

vantage_module(config INCLUDE_ROOT ${vantage_experiments_include}
               HEADERS vantage/experiments/config.h vantage/experiments/yaml_load.h
                       vantage/experiments/yaml_option_source.h)
target_link_libraries(vantage_config PUBLIC vantage::common yaml-cpp)

vantage_module(frame INTERFACE INCLUDE_ROOT ${vantage_experiments_include}
               HEADERS vantage/experiments/frame.h)
target_link_libraries(vantage_frame INTERFACE Eigen3::Eigen)

vantage_module(sim INCLUDE_ROOT ${vantage_experiments_include} HEADERS vantage/experiments/sim/)
# The image backend (issue 14): Embree ray casting, OpenCV ORB, libpng for the TUM export.
target_link_libraries(vantage_sim PUBLIC vantage::frame vantage::common Eigen3::Eigen
                                  PRIVATE vantage::config yaml-cpp embree opencv_core
                                          opencv_imgproc opencv_features2d PNG::PNG)
target_include_directories(vantage_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

vantage_module(slam INCLUDE_ROOT ${vantage_experiments_include} HEADERS vantage/experiments/slam/)
target_link_libraries(vantage_slam PUBLIC vantage::frame vantage::common Eigen3::Eigen
                                   PRIVATE Ceres::ceres)

vantage_module(runner INCLUDE_ROOT ${vantage_experiments_include} HEADERS vantage/experiments/)
# nlohmann-json is PUBLIC: json_number.h (the JSON numbers of records and ape/rpe --json).
target_link_libraries(vantage_runner PUBLIC vantage::core vantage::solvers vantage::sim
                                            vantage::slam vantage::config nlohmann_json::nlohmann_json
                                     PRIVATE yaml-cpp)
include(src/sources.cmake)

include(${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake)
file(GLOB_RECURSE vantage_config_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.yaml)
vantage_embed_files(vantage_runner BASE_DIR ${PROJECT_SOURCE_DIR} FILES ${vantage_config_files})

vantage_module(experiments INTERFACE)
target_link_libraries(vantage_experiments INTERFACE vantage::config vantage::frame vantage::sim
                                                    vantage::slam vantage::runner)

add_executable(vantage cli/main.cpp)
vantage_target_options(vantage)
target_link_libraries(vantage PRIVATE vantage::experiments CLI11::CLI11)
include(cli/sources.cmake)

install(TARGETS vantage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
