// The mechanisms issue 12 asks the sensing + SLAM to show, on the slam-check path (30 m).
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/experiments/experiment.h"
#include "vantage/experiments/slam_check.h"

namespace vantage {
namespace {

std::vector<SlamCheckResult> Check(const std::vector<std::string>& cases) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  SlamCheckOptions o;
  o.length = 30.0;
  o.cases = cases;
  StatusOr<std::vector<SlamCheckResult>> r = RunSlamCheck(*c, o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : std::vector<SlamCheckResult>{};
}

TEST(SlamCheck, GrassKeepsItsFeaturesPitchedDownAndWaterLosesTracking) {
  const std::vector<SlamCheckResult> r = Check({"forward", "pitched_down", "water_dominated"});
  ASSERT_EQ(r.size(), 3u);
  const SlamCheckResult& forward = r[0];
  const SlamCheckResult& down = r[1];
  const SlamCheckResult& water = r[2];
  // Rich grass: the whole path tracked, the budget nearly full.
  EXPECT_FALSE(forward.lost);
  EXPECT_GE(forward.mean_features, 800.0);
  EXPECT_GE(forward.segments, 1);
  // A camera pitched 45° down at grass keeps its keypoints (self-similar texture).
  EXPECT_FALSE(down.lost);
  EXPECT_GE(down.mean_features, 300.0);
  // Water filling the view from 10 m on: tracking is lost there, or drifts more.
  EXPECT_TRUE((water.lost && water.lost_at > 9.0) || water.drift_mean > forward.drift_mean)
      << "lost " << water.lost << " at " << water.lost_at << " m, drift " << water.drift_mean
      << " vs " << forward.drift_mean;
  RecordProperty("forward_drift_percent", std::to_string(forward.drift_mean));
  RecordProperty("pitched_down_drift_percent", std::to_string(down.drift_mean));
}

TEST(SlamCheck, BadOptionsAreErrors) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok());
  SlamCheckOptions o;
  o.cases = {"sideways"};
  StatusOr<std::vector<SlamCheckResult>> r = RunSlamCheck(*c, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("unknown case 'sideways'"), std::string::npos);
  o = SlamCheckOptions{};
  o.segment = 0.0;
  EXPECT_FALSE(RunSlamCheck(*c, o).ok());
  o = SlamCheckOptions{};
  o.grass_keypoint_density = -1.0;
  StatusOr<std::vector<SlamCheckResult>> density = RunSlamCheck(*c, o);
  ASSERT_FALSE(density.ok());
  EXPECT_NE(density.status().message().find("grass keypoint density"), std::string::npos);
}

// The check world's grass density reaches the feature model: with a third of the view on
// water, the default grass still fills most of ORB-SLAM2's 1000-keypoint budget (calibrated
// against the image backend, docs/slam.md), 40 % of it does not.
TEST(SlamCheck, GrassDensitySetsTheFeatureModelsCandidates) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok());
  SlamCheckOptions o;
  o.length = 4.0;
  o.segment = 2.0;
  o.cases = {"half_water"};
  StatusOr<std::vector<SlamCheckResult>> base = RunSlamCheck(*c, o);
  o.grass_keypoint_density = 0.4 * SlamCheckOptions{}.grass_keypoint_density;
  StatusOr<std::vector<SlamCheckResult>> sparse = RunSlamCheck(*c, o);
  ASSERT_TRUE(base.ok() && sparse.ok());
  EXPECT_GT((*base)[0].mean_features, 900.0);
  EXPECT_LE((*base)[0].mean_features, 1000.0);
  EXPECT_LT((*sparse)[0].mean_features, (*base)[0].mean_features - 150.0);
}

// sensing-check: the same case through both camera backends, side by side (issue 14).
TEST(SensingCheck, RunsTheCaseThroughEachBackendWithTheSamePoses) {
  StatusOr<Config> c = LoadExperimentConfig("", {});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  SlamCheckOptions o;
  o.length = 8.0;  // short: the images backend renders every frame
  o.segment = 4.0;
  o.cases = {"forward"};
  StatusOr<std::vector<SensingCheckRow>> rows = RunSensingCheck(*c, o, {"features", "images"});
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 2u);
  const SlamCheckResult& features = (*rows)[0].result;
  const SlamCheckResult& images = (*rows)[1].result;
  EXPECT_EQ((*rows)[0].backend, "features");
  EXPECT_EQ((*rows)[1].backend, "images");
  // The same path and frame rate: the same number of frames, both tracked throughout.
  EXPECT_EQ(features.frames, images.frames);
  EXPECT_FALSE(features.lost);
  EXPECT_FALSE(images.lost);
  // Rendered grass through OpenCV ORB fills most of the 1000-feature budget (issue 14: >= 500).
  EXPECT_GE(images.mean_features, 500.0);
  // Every frame is logged and its associations judged against ground truth; only the feature
  // backend has landmark ids. On grass few re-associations are wrong (the feature model's
  // wrong ones are near neighbours with alike descriptors).
  EXPECT_EQ(features.frame_log.size(), static_cast<std::size_t>(features.frames));
  EXPECT_EQ(images.frame_log.size(), static_cast<std::size_t>(images.frames));
  EXPECT_GT(features.judged, 1000);
  EXPECT_GT(images.judged, 1000);
  EXPECT_GT(features.judged_by_id, 1000);
  EXPECT_EQ(images.judged_by_id, 0);
  EXPECT_LT(features.wrong_rate_by_id, 2.0);
  EXPECT_LT(features.wrong_rate, 2.0);
  EXPECT_LT(images.wrong_rate, 5.0);
  EXPECT_DOUBLE_EQ(features.mean_water_share, 0.0);
  const std::string frames = FormatSensingCheckFrames(*rows);
  EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), features.frames + images.frames + 1);
  EXPECT_NE(frames.find("\nimages,forward,0,"), std::string::npos);
  const std::string table = FormatSensingCheck(*rows);
  EXPECT_NE(table.find("case\tbackend\tframes"), std::string::npos) << table;
  EXPECT_NE(table.find("forward\timages/features\t"), std::string::npos) << table;
  // A backend that is not a camera.model value names the key.
  StatusOr<std::vector<SensingCheckRow>> bad = RunSensingCheck(*c, o, {"pixels"});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("camera.model"), std::string::npos)
      << bad.status().message();
}

}  // namespace
}  // namespace vantage
