vantage_add_benchmark(vantage_planning_bench
  SOURCES planning_bench.cpp
  LIBS vantage::core vantage::solvers)

vantage_add_benchmark(vantage_model_bench
  SOURCES model_bench.cpp
  LIBS vantage::core)
