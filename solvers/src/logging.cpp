#include "vantage/solvers/logging.h"

#include <glog/logging.h>

#include <mutex>

namespace vantage {

void InitLogging(const char* program_name) {
  static std::once_flag once;
  std::call_once(once, [program_name] {
    google::InitGoogleLogging(program_name != nullptr ? program_name : "vantage");
    // Ceres' progress logging is noise for a CLI; keep warnings and errors.
    FLAGS_minloglevel = google::GLOG_WARNING;
    FLAGS_logtostderr = true;
  });
}

}  // namespace vantage
