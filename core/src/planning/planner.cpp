#include "vantage/planning/planner.h"

namespace vantage {

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "OK";
    case PlanStatus::kFallbackMotionDirection:
      return "FALLBACK_MOTION_DIRECTION";
    case PlanStatus::kFallbackSingleStep:
      return "FALLBACK_SINGLE_STEP";
    case PlanStatus::kFailed:
      return "FAILED";
  }
  return "UNKNOWN";
}

}  // namespace vantage
