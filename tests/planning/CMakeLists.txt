vantage_add_test(vantage_planning_tests
  SOURCES sampling_test.cpp polynomial_test.cpp gimbal_test.cpp horizon_test.cpp
          planners_test.cpp io_test.cpp
  LIBS vantage::core)

vantage_add_test(vantage_planning_factory_tests
  SOURCES planner_factory_test.cpp
  LIBS vantage::experiments)
