// libFuzzer target: the csv point-file reader on arbitrary bytes.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "vantage/io/point_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const auto points = vantage::ReadPointCsv(in, "fuzz");
  if (points.ok()) {
    for (const auto& p : *points) {
      if (!p.position.allFinite()) std::abort();
    }
  }
  return 0;
}
