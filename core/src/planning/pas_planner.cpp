// PAS, the passive baseline (planners.h).

#include "planner_detail.h"
#include "vantage/map/information_map.h"

namespace vantage {
namespace {

using namespace planner_detail;

class PasPlanner final : public Planner {
 public:
  explicit PasPlanner(PasOptions o) : o_(std::move(o)), gimbal_(o_.common.gimbal) {}
  std::string Name() const override { return "pas"; }
  PlanResult Plan(const PlanningInput& in) override {
    const auto start = Clock::now();
    if (Status s = ValidateInput(in); !s.ok()) return Failed(s);
    PlanResult r;
    r.status = PlanStatus::kOk;
    const double pitch = FixedViewPitch(o_.common);
    r.landing_point = FixedViewLandingPoint(in, gimbal_, 0.0, pitch, o_.common.fallback_distance);
    LocalInformation local =
        LocalInformation::OnDemand(*in.map, r.landing_point, o_.common.gain.neighborhood_radius);
    local.SetLayer(o_.common.gain.layer);
    r.objective = -local.NeighborhoodInformation(
        gimbal_.CenterInWorld(in.base_pose), r.landing_point, o_.common.gain.neighborhood_radius);
    Finish(in, gimbal_, start, &r);
    // The camera is fixed to the base: report the fixed angles, not the IK of the point.
    r.yaw = 0.0;
    r.pitch = pitch;
    return r;
  }

 private:
  PasOptions o_;
  GimbalKinematics gimbal_;
};

}  // namespace

const OptionSchema<PasOptions>& PasOptions::Schema() {
  static const OptionSchema<PasOptions> s =
      OptionSchema<PasOptions>().Include(&PasOptions::common, PlannerCommonOptions::Schema());
  return s;
}

StatusOr<std::unique_ptr<Planner>> CreatePasPlanner(const PasOptions& o) {
  return Make<PasPlanner>(o);
}

}  // namespace vantage
