vantage_add_benchmark(vantage_slam_bench SOURCES slam_bench.cpp LIBS vantage::experiments)
target_include_directories(vantage_slam_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/experiments)
