// The `gain.layer` option of the planner registry: parsed values reach the planner's score.
#include <gtest/gtest.h>

#include "vantage/experiments/planner_factory.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

TEST(PlannerFactoryGainLayer, ParsesLayerAndNamesBadValues) {
  auto map = InformationMap::Create({});
  ASSERT_TRUE(map.ok());
  PointId id = 0;
  for (int i = 0; i < 30; ++i) {
    for (int j = -10; j < 10; ++j) {
      for (int k = 0; k <= (i * j + 40) % 3; ++k) {
        ASSERT_TRUE(map->Insert(id++, {0.2 + 0.4 * i, 0.2 + 0.4 * j, 0.1 + 0.01 * k}).ok());
      }
    }
  }
  PlanningInput in;
  in.map = &*map;
  for (int t = 1; t <= 6; ++t) in.future_base_positions.emplace_back(0.3 * t, 0.0, 0.0);
  in.base_velocity = {3.0, 0.0, 0.0};
  double objective[3];
  const char* names[] = {"fisher", "distribution", "weighted"};
  for (int l = 0; l < 3; ++l) {
    auto p = CreatePlanner("pas", {{"gain.layer", names[l]}});
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    const PlanResult r = (*p)->Plan(in);
    ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
    objective[l] = r.objective;
    if (l == 1) {  // I^D does not depend on the camera: Σ I^D around the landing point.
      double direct = 0.0;
      map->ForEachVoxelWithin(r.landing_point, 0.8,
                              [&](const VoxelView& v) { direct += v.distribution; });
      ASSERT_GT(direct, 0.0);
      EXPECT_NEAR(r.objective, -direct, 1e-12 * direct);
    }
  }
  auto dflt = CreatePlanner("pas");
  ASSERT_TRUE(dflt.ok());
  EXPECT_EQ((*dflt)->Plan(in).objective, objective[2]);  // default: weighted (Eq. 9)
  EXPECT_NE(objective[0], objective[2]);
  EXPECT_NE(objective[1], objective[2]);
  auto bad = CreatePlanner("iglov", {{"gain.layer", "both"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("gain.layer"), std::string::npos);
}

}  // namespace
}  // namespace vantage
