#pragma once
// SolverParams: the string key/value options a solver is created with (typically straight from
// a YAML config). Each solver documents its keys in its Options struct; an unknown key or a
// malformed value is an InvalidArgument naming the key.

#include <map>
#include <string>

namespace vantage {

using SolverParams = std::map<std::string, std::string>;

}  // namespace vantage
