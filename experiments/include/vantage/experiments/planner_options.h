#pragma once
// Reading a planner's Options struct with its schema (vantage/common/options.h). Each Options
// struct declares its keys in a static Schema() next to the struct (core/src/planning/: the
// common keys sampling.*, gain.* and the planner's gimbal limits in
// PlannerCommonOptions::Schema(), then each planner's own); its IsValid() checks the same
// declarations. A planner maker of the registry reads its options with:
//
//   struct MyOptions {
//     PlannerCommonOptions common;
//     double weight = 0.5;
//     static const OptionSchema<MyOptions>& Schema() {
//       static const OptionSchema<MyOptions> s = OptionSchema<MyOptions>()
//           .Include(&MyOptions::common, PlannerCommonOptions::Schema())
//           .Add({.key = "my.weight", .doc = "weight of my term", .lo = 0.0}, &MyOptions::weight);
//       return s;
//     }
//     bool IsValid(std::string* error) const { return Schema().Check(*this, error); }
//   };
//   StatusOr<std::unique_ptr<Planner>> MakeMy(const OptionSource& src, const PlannerEnvironment& env) {
//     MyOptions o;
//     VANTAGE_RETURN_IF_ERROR(ReadPlannerOptions(MyOptions::Schema(), src, env, &o));
//     return CreateMyPlanner(o);
//   }
//   // experiments/src/planner_factory.cpp, kPlanners: {"my", &MakeMy, &Describe<MyOptions>},
// and a YAML default for each new key in configs/defaults.yaml (optional: a declared key without
// one keeps the member initializer).

#include "vantage/common/options.h"
#include "vantage/experiments/planner_factory.h"
#include "vantage/planning/planners.h"

namespace vantage {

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
