vantage_add_benchmark(vantage_planning_bench
  SOURCES planning_bench.cpp
  LIBS vantage::core vantage::solvers)
