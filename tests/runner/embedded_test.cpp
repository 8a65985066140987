#include "vantage/experiments/embedded_files.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "vantage/experiments/config.h"

namespace vantage {
namespace {

TEST(EmbeddedFiles, DefaultsMatchTheSourceTreeAndParse) {
  std::optional<std::string_view> text = FindEmbeddedFile("configs/defaults.yaml");
  ASSERT_TRUE(text.has_value());
  std::ifstream in(std::string(VANTAGE_SOURCE_DIR) + "/configs/defaults.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(*text, ss.str());
  StatusOr<Config> c = Config::FromYaml(*text, "configs/defaults.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  // Table I of the paper.
  EXPECT_EQ(*c->GetDouble("map.resolution", 0, 10), 0.4);
  EXPECT_EQ(*c->GetInt("polynomial.degree", 0, 20), 6);
  EXPECT_EQ(*c->GetInt("horizon.length", 1, 100), 6);
  EXPECT_EQ(*c->GetDouble("horizon.lambda_smo", 0, 10), 0.12);
  EXPECT_EQ(*c->GetInt("sampling.n_ap", 0, 100), 10);
  EXPECT_EQ(*c->GetInt("sampling.n_sp", 0, 100), 18);
  EXPECT_FALSE(FindEmbeddedFile("configs/none.yaml").has_value());
}

}  // namespace
}  // namespace vantage
