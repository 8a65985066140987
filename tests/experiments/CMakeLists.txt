vantage_add_test(vantage_slam_tests SOURCES slam_rgbd_test.cpp LIBS vantage::experiments)
