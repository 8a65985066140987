vantage_add_benchmark(vantage_solvers_bench
  SOURCES solvers_bench.cpp
  LIBS vantage::solvers)
target_include_directories(vantage_solvers_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/solvers)
