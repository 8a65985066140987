vantage_add_test(vantage_runner_tests
  SOURCES config_test.cpp results_test.cpp embedded_test.cpp experiment_test.cpp
          closed_loop_test.cpp regression_eval_test.cpp map_eval_test.cpp export_test.cpp
  LIBS vantage::experiments)
