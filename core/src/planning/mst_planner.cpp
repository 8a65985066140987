// MST, Monte-Carlo sampling in task space (planners.h).
#include <cmath>
#include <numbers>
#include <random>

#include "planner_detail.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

using namespace planner_detail;

class MstPlanner final : public Planner {
 public:
  explicit MstPlanner(MstOptions o) : o_(std::move(o)), gimbal_(o_.common.gimbal), rng_(o_.seed) {}
  std::string Name() const override { return "mst"; }
  void Reset() override { rng_.seed(o_.seed); }
  PlanResult Plan(const PlanningInput& in) override {
    const auto start = Clock::now();
    if (Status s = ValidateInput(in); !s.ok()) return Failed(s);
    const Step now = CurrentStep(in, gimbal_);
    const GainOptions& gain = o_.common.gain;
    local_.ResetOnDemand(*in.map, now.camera,
                         o_.max_distance + gain.neighborhood_radius + gain.surface_search_radius);
    local_.SetLayer(gain.layer);
    const LocalInformation& local = local_;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double best_info = 0.0;
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    bool found = false;
    for (int k = 0; k < o_.num_samples; ++k) {
      // Uniform in the disc: r = R√u.
      const double r = o_.max_distance * std::sqrt(unit(rng_));
      const double a = 2.0 * std::numbers::pi * unit(rng_);
      const double x = now.camera.x() + r * std::cos(a);
      const double y = now.camera.y() + r * std::sin(a);
      const Eigen::Vector3d p(x, y, LandingHeight(local, x, y, now.ground, gain));
      const double info = local.NeighborhoodInformation(now.camera, p, gain.neighborhood_radius);
      if (info > best_info) {
        best_info = info;
        best = p;
        found = true;
      }
    }
    PlanResult res;
    if (!found) {
      res = MotionDirectionFallback(
          now, local, o_.common,
          local.empty() ? "empty map near the robot" : "no information at any sample");
    } else {
      res.status = PlanStatus::kOk;
      res.landing_point = best;
      res.objective = -best_info;
    }
    Finish(in, gimbal_, start, &res);
    return res;
  }

 private:
  MstOptions o_;
  GimbalKinematics gimbal_;
  std::mt19937_64 rng_;
  LocalInformation local_;  // buffers reused across cycles
};

}  // namespace

const OptionSchema<MstOptions>& MstOptions::Schema() {
  using O = MstOptions;
  // MST landing points per cycle (the paper: 500).
  constexpr int kMaxMstSamples = 100000;
  static const OptionSchema<O> s =
      OptionSchema<O>()
          .Include(&O::common, PlannerCommonOptions::Schema())
          .Add({.key = "mst.num_samples", .doc = "random landing points per cycle (Sec. V-C)",
                .lo = 1, .hi = kMaxMstSamples},
               &O::num_samples)
          .Add({.key = "mst.max_distance", .unit = "m", .doc = "sampling radius (Sec. V-C)",
                .lo = 0.0, .lo_open = true},
               &O::max_distance);
  return s;
}

StatusOr<std::unique_ptr<Planner>> CreateMstPlanner(const MstOptions& o) {
  return Make<MstPlanner>(o);
}

}  // namespace vantage
