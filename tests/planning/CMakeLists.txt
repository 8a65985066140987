vantage_add_test(vantage_planning_tests
  SOURCES sampling_test.cpp polynomial_test.cpp gimbal_test.cpp horizon_test.cpp
          planners_test.cpp io_test.cpp gain_layer_test.cpp iglov_consistency_test.cpp
          iglov_release_test.cpp ablation_test.cpp
  LIBS vantage::core)

vantage_add_test(vantage_planning_factory_tests
  SOURCES planner_factory_test.cpp planner_factory_layer_test.cpp option_errors_test.cpp
  LIBS vantage::experiments)

# The `vantage plan` CLI end to end: JSON records with the contract fields; bad files name the
# file and line.
set(PLAN_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME vantage_plan_cli_json
         COMMAND vantage plan --map ${PLAN_DATA}/cli_map.csv --trajectory ${PLAN_DATA}/cli_base.tum
                 --solver nlopt-lbfgs --json)
set_tests_properties(vantage_plan_cli_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"t\":0\\.2[0-9]*,\"landing_point\":\\[[-0-9.e]+,[0-9.e]+,[-0-9.e]+\\],\"yaw\":[0-9.e]+,\"pitch\":[-0-9.e]+,\"objective\":[-0-9.e]+,\"status\":\"OK\".*\"summary\":{\"solver\":\"nlopt-lbfgs\"")
add_test(NAME vantage_plan_cli_bad_trajectory
         COMMAND vantage plan --map ${PLAN_DATA}/cli_map.csv --trajectory ${PLAN_DATA}/cli_bad.tum)
set_tests_properties(vantage_plan_cli_bad_trajectory PROPERTIES WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "cli_bad\\.tum:2: expected 8 values")
