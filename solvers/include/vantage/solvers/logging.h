#pragma once
// Debian's Ceres links glog statically into its users; glog must be initialised once per
// process before Ceres logs. Call InitLogging(argv[0]) at the start of main(); repeated calls
// are harmless.

namespace vantage {

void InitLogging(const char* program_name);

}  // namespace vantage
