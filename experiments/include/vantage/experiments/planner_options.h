#pragma once
// Option schemas of the planners (vantage/common/options.h): the configuration keys every
// planner shares (sampling.*, gain.*, the planner's gimbal limits) and each planner's own.
// A planner maker of the registry reads its Options struct with its schema:
//
//   const OptionSchema<MyOptions>& MySchema() {
//     static const OptionSchema<MyOptions> s = OptionSchema<MyOptions>()
//         .Include(&MyOptions::common, PlannerCommonSchema())
//         .Add({.key = "my.weight", .doc = "weight of my term", .lo = 0.0}, &MyOptions::weight);
//     return s;
//   }
//   StatusOr<std::unique_ptr<Planner>> MakeMy(const OptionSource& src, const PlannerEnvironment& env) {
//     MyOptions o;
//     VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(MySchema(), src, env, &o));
//     return CreateMyPlanner(o);
//   }
//   // experiments/src/planner_factory.cpp, kPlanners: {"my", &MakeMy, &Describe<MySchema>},
// and a YAML default for each new key in configs/defaults.yaml (optional: a declared key without
// one keeps the member initializer).

#include "vantage/common/options.h"
#include "vantage/experiments/planner_factory.h"
#include "vantage/planning/planners.h"

namespace vantage {

// sampling.* and gain.*, also read by the regression evaluation (regression_eval.h).
const OptionSchema<SamplingOptions>& SamplingSchema();
const OptionSchema<GainOptions>& GainSchema();
const OptionSchema<PlannerCommonOptions>& PlannerCommonSchema();
const OptionSchema<PasOptions>& PasSchema();
const OptionSchema<UsvOptions>& UsvSchema();
const OptionSchema<MstOptions>& MstSchema();
const OptionSchema<RsdtOptions>& RsdtSchema();
const OptionSchema<IglovOptions>& IglovSchema();

// The schema's keys from `source`, then what the environment knows (the gimbal mount; the seed
// of options with a `seed` member).
template <typename O>
Status ReadPlannerOptions(const OptionSchema<O>& schema, const OptionSource& source,
                          const PlannerEnvironment& environment, O* out) {
  VANTAGE_RETURN_IF_ERROR(schema.Read(source, out));
  if (environment.gimbal_mount) out->common.gimbal.mount_offset = *environment.gimbal_mount;
  if constexpr (requires { out->seed; }) {
    if (environment.seed) out->seed = *environment.seed;
  }
  return Status::Ok();
}

}  // namespace vantage
