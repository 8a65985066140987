#pragma once
// Shared helpers of the metrics tests: paths of the real trajectories vendored in tests/data/
// and small temporary files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace vantage::testing_util {

inline std::string DataPath(const std::string& file) {
  return std::string(VANTAGE_TEST_DATA_DIR) + "/trajectories/" + file;
}

// A fresh file under gtest's temp dir, named after the running test, holding `content`.
inline std::string WriteTempFile(const std::string& name, const std::string& content) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) /
      (std::string("vantage_metrics_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path.string();
}

inline std::string TempPath(const std::string& name) {
  return WriteTempFile(name, "");
}

}  // namespace vantage::testing_util
