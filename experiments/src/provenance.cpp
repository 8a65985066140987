#include "vantage/experiments/provenance.h"

#include <unistd.h>

#include <array>

#include "vantage/common/version.h"

namespace vantage {

Provenance CurrentProvenance() {
  Provenance p;
  p.version = kVersion;
  p.git_sha = kGitSha;
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) p.host = host.data();
  return p;
}

}  // namespace vantage
