# Map module tests (paper Sec. III). OctoMap is linked to check the key layout and the .ot export.
vantage_add_test(vantage_map_tests
  SOURCES fisher_test.cpp information_map_test.cpp
  LIBS vantage::core octomap octomath)
