# Experiment sources, listed relative to experiments/.
target_sources(vantage_experiments PRIVATE src/slam/rgbd_slam.cpp src/slam/slam_options.cpp)
