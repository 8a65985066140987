// libFuzzer target: the euroc trajectory reader on arbitrary bytes. Any input must give a
// trajectory or a Status, never a crash, a sanitizer report or a non-finite pose.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "vantage/metrics/trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const vantage::StatusOr<vantage::StampedTrajectory> t =
      vantage::ReadTrajectory(in, "fuzz", vantage::TrajectoryFormat::kEuroc);
  if (t.ok()) {
    if (!t->Validate().ok()) std::abort();  // a reader must not return non-finite poses
    if (t->source_lines.size() != t->size()) std::abort();
  }
  return 0;
}
