vantage_add_test(vantage_solvers_tests
  SOURCES solver_contract_test.cpp solver_registry_test.cpp test_problems_test.cpp
  LIBS vantage::solvers)
