#pragma once
// Provenance stamped on every result record and benchmark log: what produced it.

#include <string>

namespace vantage {

struct Provenance {
  std::string version;  // vantage version (CMake project version)
  std::string git_sha;  // commit the binary was built from ("unknown" outside git)
  std::string host;     // hostname of the machine that ran it
};

Provenance CurrentProvenance();

}  // namespace vantage
