vantage_add_benchmark(vantage_sim_bench SOURCES sim_bench.cpp LIBS vantage::experiments)
target_compile_definitions(vantage_sim_bench PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_add_benchmark(vantage_slam_bench SOURCES slam_bench.cpp LIBS vantage::experiments)
target_include_directories(vantage_slam_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/experiments)
