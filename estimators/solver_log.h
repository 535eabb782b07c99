// solver_log.h: Ceres reports through glog, whose lines ("WARNING: Logging
// before InitGoogleLogging() ...", "Covariance matrix is near rank
// deficient") mean nothing to a user. The estimators turn them off before
// their first solve and say what matters in their own results instead.
#pragma once

namespace gyrocal {

// Idempotent and thread-safe. Leaves a glog the host program set up itself
// as it is, except that it raises the level shown to FATAL.
void QuietSolverLog();

}  // namespace gyrocal
