// IGLOV's single-step view (Eq. 13-19: degree-6 polynomial per circle, best point, best
// circle) against RSDT's best sample of the same Eq. 10-12 gains, on planning inputs dumped
// from the Sim2 closed loop (data/iglov_consistency/*.txt: SLAM map points, base pose, next
// base position).
//
// Property: with the horizon reduced to one step and no smoothness (L = 1, λ_smo = 0), the
// polynomial only refines the sampled optimum between samples, so IGLOV's view angle θ (from
// the motion direction, about the step's camera) lies within one sample spacing Δθ of RSDT's
// best sample. This is what makes IGLOV's views stay close to the motion direction whenever
// RSDT's do (paper Sec. V).
//
// Finding (see docs/planning.md, "Best point"): with the best point sought over the whole
// θ ∈ [−π, π] the property fails on real gains. The gains of a circle are not smooth at the
// 20° sample spacing (d_n = 0.8 m against 0.7-2.1 m between samples) and g = S(1 − |θ|/π)
// peaks sharply at θ = 0; a degree-6 least-squares fit resolves ~1 rad, flattens that peak
// (RMS residual ~0.1 of a peak of ~0.9) and moves its maximum 0.2-0.6 rad toward the side
// with more information. No sign, index or normalisation error is involved: the polynomial
// maxima of the circles are where the fits peak. Selecting the circle by the largest fitted
// value has the same cause: a flattened sharp peak loses against a broad, lower bump on
// another circle. The fix restricts the per-circle search to ±search_half_width·Δθ around
// the circle's best sample (best_point.search_half_width = 1) and takes the circle of the best
// sample (best_point.circle = kBestSample); both are options, the paper's rules stay default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "test_solver.h"
#include "vantage/map/information_map.h"
#include "vantage/planning/gimbal.h"
#include "vantage/planning/planners.h"
#include "vantage/planning/sampling.h"

namespace vantage {
namespace {

// The simulator's gimbal mount in the base frame (experiments/sim/gimbal.h), which the closed
// loop passes to the planners.
const Eigen::Vector3d kSimMountOffset(0.1, 0.0, 0.4);

struct DumpedInput {
  std::string name;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d future = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points;
};

std::vector<DumpedInput> LoadInputs() {
  std::vector<DumpedInput> inputs;
  const std::filesystem::path dir =
      std::filesystem::path(VANTAGE_SOURCE_DIR) / "tests/planning/data/iglov_consistency";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".txt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    DumpedInput in;
    in.name = path.filename().string();
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
      std::istringstream s(line);
      std::string key;
      s >> key;
      if (key == "base") {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) s >> in.base.matrix()(r, c);
      } else if (key == "future") {
        s >> in.future.x() >> in.future.y() >> in.future.z();
      } else if (key == "point") {
        Eigen::Vector3d p;
        s >> p.x() >> p.y() >> p.z();
        in.points.push_back(p);
      }
    }
    inputs.push_back(std::move(in));
  }
  return inputs;
}

Eigen::Isometry3d LevelPose(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position;
  return T;
}

TEST(IglovConsistency, SingleStepBestPointIsNearRsdtBestSampleOnSim2Inputs) {
  const std::vector<DumpedInput> inputs = LoadInputs();
  ASSERT_EQ(inputs.size(), 12u);
  PlannerCommonOptions common;
  common.gimbal.mount_offset = kSimMountOffset;
  IglovOptions iglov_options;
  iglov_options.common = common;
  iglov_options.horizon.horizon_length = 1;
  iglov_options.horizon.lambda_smo = 0.0;
  // The fix (docs/planning.md, "Search window"): the best point within one sample spacing of
  // each circle's best sample, on the circle of the best sample.
  iglov_options.best_point.search_half_width = 1.0;
  iglov_options.best_point.circle = BestPointOptions::Circle::kBestSample;
  RsdtOptions rsdt_options;
  rsdt_options.common = common;
  const double spacing = common.sampling.angle_step;
  const GimbalKinematics gimbal(common.gimbal);
  // θ of a returned point is measured about a camera up to rounding of the IK/pose algebra.
  constexpr double kAngleSlack = 1e-6;

  int disagreements = 0;
  for (const DumpedInput& d : inputs) {
    SCOPED_TRACE(d.name);
    auto map = InformationMap::Create(InformationMapOptions{});
    ASSERT_TRUE(map.ok());
    for (size_t i = 0; i < d.points.size(); ++i) ASSERT_TRUE(map->Insert(i, d.points[i]).ok());

    // IGLOV plans its single step at the next base position, level, facing the motion.
    const double motion_yaw = YawOf(d.future - d.base.translation());
    const Eigen::Isometry3d step_pose = LevelPose(d.future, motion_yaw);
    const Eigen::Vector3d step_camera = gimbal.CenterInWorld(step_pose);
    PlanningInput iglov_in;
    iglov_in.map = &*map;
    iglov_in.base_pose = d.base;
    iglov_in.future_base_positions = {d.future};
    // RSDT on the same sample grid: the same camera and motion direction.
    PlanningInput rsdt_in;
    rsdt_in.map = &*map;
    rsdt_in.base_pose = step_pose;
    rsdt_in.future_base_positions = {d.future + (d.future - d.base.translation())};

    auto iglov =
        CreateIglovPlanner(iglov_options, std::make_unique<testing::ProjectedGradientSolver>());
    auto rsdt = CreateRsdtPlanner(rsdt_options);
    ASSERT_TRUE(iglov.ok() && rsdt.ok());
    const PlanResult a = (*iglov)->Plan(iglov_in);
    const PlanResult b = (*rsdt)->Plan(rsdt_in);
    ASSERT_EQ(a.status, PlanStatus::kOk) << a.message;
    ASSERT_EQ(b.status, PlanStatus::kOk) << b.message;
    auto theta_of = [&](const Eigen::Vector3d& p) {
      return WrapAngle(YawOf(p - step_camera) - motion_yaw);
    };
    const double theta_iglov = theta_of(a.landing_point);
    const double theta_rsdt = theta_of(b.landing_point);
    const double gap = std::abs(WrapAngle(theta_iglov - theta_rsdt));
    if (gap > spacing + kAngleSlack) ++disagreements;
    EXPECT_LE(gap, spacing + kAngleSlack)
        << "iglov θ = " << theta_iglov << " rad, rsdt best sample θ = " << theta_rsdt << " rad";
  }
  EXPECT_EQ(disagreements, 0);
}

}  // namespace
}  // namespace vantage
