#include <gtest/gtest.h>

#include "vantage/solvers/logging.h"

int main(int argc, char** argv) {
  vantage::InitLogging(argv[0]);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
