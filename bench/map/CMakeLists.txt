# Map benchmarks (issue 2 "Speed"): run with --benchmark_format=json.
vantage_add_benchmark(vantage_map_bench
  SOURCES information_map_bench.cpp
  LIBS vantage::core vantage::experiments)
