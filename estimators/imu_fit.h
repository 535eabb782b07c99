// imu_fit.h: an IMU calibrated without a rate table (calib/imu.h): the
// multi-position method of Tedaldi, Pretto and Menegatti (ICRA 2014), with
// sigmas, term tests and the checks of docs/imu.md.
//
// Three stages, each small and well posed, in the order the physics gives:
//  1. the accelerometers from the static poses, |f| = local gravity (9
//     parameters; the poses' threshold is the one of several that fits
//     best);
//  2. each gyro's drift from the poses' mean rates: its bias and, where the
//     plan's g_sensitivity asks, the g-terms that pass their test; the Earth
//     rate's vertical part is taken out (the pose's up is known), the
//     horizontal part (unknown heading) stays in the scatter;
//  3. the gyros' eps_K and input axes in the accelerometers' frame: the
//     calibrated rates integrated over each rotation (exact quaternion steps
//     at the data's time stamps) must carry one pose's gravity direction to
//     the next's.
// Stages 2 and 3 are run twice, so that the drift is taken at the fitted
// scale. Two stages, not one joint problem: the accelerometers' sigmas then
// rest on the static data alone, and the gyro stage's on the rotations;
// the accelerometers' uncertainty is carried into the gyros' covariance by
// its Jacobian (docs/imu.md).
#pragma once

#include <vector>

#include "calib/imu.h"
#include "calib/imu_spec.h"

namespace gyrocal {

struct ImuFitOptions {
  // Threshold multiples of the initial interval's variance to try.
  std::vector<double> thresholds = {2, 3, 4, 5, 6, 7, 8, 9, 10};
  bool select_terms = true;  // test the g-terms; false: keep every one
};

// Fits a session. Throws Error (naming the file) when the data cannot
// determine the model: too few poses or rotations, a direction no pose
// faces, a gyro reading the other way to the accelerometers.
ImuFit FitImuSession(const ImuPlan& plan, const ImuSamples& samples, const ImuFitOptions& options = {});


}  // namespace gyrocal
