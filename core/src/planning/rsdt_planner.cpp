// RSDT: Eq. 10 sampling + Eq. 12 gain, the best sample (planners.h).

#include "planner_detail.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

using namespace planner_detail;

class RsdtPlanner final : public Planner {
 public:
  explicit RsdtPlanner(RsdtOptions o) : o_(std::move(o)), gimbal_(o_.common.gimbal) {}
  std::string Name() const override { return "rsdt"; }
  PlanResult Plan(const PlanningInput& in) override {
    const auto start = Clock::now();
    if (Status s = ValidateInput(in); !s.ok()) return Failed(s);
    const Step now = CurrentStep(in, gimbal_);
    local_.ResetOnDemand(*in.map, now.camera, RegionRadius(o_.common));
    local_.SetLayer(o_.common.gain.layer);
    const LocalInformation& local = local_;
    SampleGrid grid = EvaluateSampleGrid(local, now.camera, now.motion_yaw, now.ground,
                                         o_.common.sampling, o_.common.gain);
    SampleGrid* grids[] = {&grid};
    NormalizeGains(o_.common.gain, grids);
    PlanResult r;
    if (local.empty() || !(grid.MaxInformation() > 0.0)) {
      r = MotionDirectionFallback(
          now, local, o_.common,
          local.empty() ? "empty map near the robot" : "all sample gains are zero");
    } else {
      const int best = grid.BestIndex();
      r.status = PlanStatus::kOk;
      r.landing_point = grid.points[static_cast<size_t>(best)];
      r.objective = -grid.gains[static_cast<size_t>(best)];
    }
    Finish(in, gimbal_, start, &r);
    return r;
  }

 private:
  RsdtOptions o_;
  GimbalKinematics gimbal_;
  LocalInformation local_;  // buffers reused across cycles
};

}  // namespace

const OptionSchema<RsdtOptions>& RsdtOptions::Schema() {
  static const OptionSchema<RsdtOptions> s =
      OptionSchema<RsdtOptions>().Include(&RsdtOptions::common, PlannerCommonOptions::Schema());
  return s;
}

StatusOr<std::unique_ptr<Planner>> CreateRsdtPlanner(const RsdtOptions& o) {
  return Make<RsdtPlanner>(o);
}

}  // namespace vantage
