#include "vantage/planning/planner.h"

namespace vantage {}  // namespace vantage
