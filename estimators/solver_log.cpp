#include "estimators/solver_log.h"

#include <glog/logging.h>

#include <mutex>

namespace gyrocal {

void QuietSolverLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    FLAGS_logtostderr = false;
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("gyrocal");
  });
}

}  // namespace gyrocal
