#include "vantage/common/status.h"

namespace vantage {

std::string Status::ToString() const {
  if (ok()) return "OK";
  return std::string(vantage::Name(code_)) + ": " + message_;
}

}  // namespace vantage
