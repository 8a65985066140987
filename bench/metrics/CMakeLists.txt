# Metrics benchmarks: association + APE of TUM fr2/desk (20957-pose ground truth vs 2893-pose
# ORB-SLAM estimate). Target (issue 4): < 50 ms on one core.
vantage_add_benchmark(vantage_metrics_bench SOURCES metrics_bench.cpp LIBS vantage::core)
target_compile_definitions(vantage_metrics_bench PRIVATE
  VANTAGE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
