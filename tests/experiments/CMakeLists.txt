vantage_add_test(vantage_slam_tests SOURCES slam_rgbd_test.cpp slam_residual_test.cpp
  LIBS vantage::experiments Ceres::ceres)
target_include_directories(vantage_slam_tests PRIVATE ${PROJECT_SOURCE_DIR}/experiments/src)
