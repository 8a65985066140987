# vantage::experiments tests. Simulator: sim_*_test.cpp; SLAM estimator: slam_*_test.cpp.
vantage_add_test(vantage_sim_tests
  SOURCES sim_world_test.cpp sim_trajectory_test.cpp sim_gimbal_test.cpp
          sim_observer_test.cpp sim_config_test.cpp sim_simulator_test.cpp
  LIBS vantage::experiments)
vantage_add_test(vantage_slam_tests SOURCES slam_rgbd_test.cpp slam_matching_test.cpp slam_residual_test.cpp
  LIBS vantage::experiments Ceres::ceres)
target_include_directories(vantage_slam_tests PRIVATE ${PROJECT_SOURCE_DIR}/experiments/src)
