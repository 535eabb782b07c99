// pose_detection.h: the static poses of an IMU session (calib/imu.h), found
// in the data, and the rotations between them.
//
// A sample is still when, over a centred window, the variance of the
// accelerometers (the norm of the three axes' variances) and the mean square
// of the gyros' rates less their initial mean both stay under a multiple of
// what the initial static interval shows. The multiple is the threshold; the
// fit (estimators/imu_fit.h) tries several and keeps the most consistent.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "calib/imu.h"

namespace gyrocal {

inline constexpr double kPoseOutlierSigmas = 10.0;

struct StaticPose {
  int64_t begin = 0, end = 0;  // sample indices [begin, end)
  double t_begin_s = 0, t_end_s = 0;
  Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero();   // data unit
  Eigen::Vector3d rate_mean = Eigen::Vector3d::Zero();  // data unit
  Eigen::Vector3d acc_sem = Eigen::Vector3d::Zero();    // standard error of acc_mean
  // Samples left out of the means: beyond kPoseOutlierSigmas robust sigmas
  // of the pose's median (a spike from the bus or the sensor), and the
  // first one's time.
  int outliers = 0;
  double first_outlier_s = 0;
  int64_t samples() const { return end - begin; }
  double duration_s() const { return t_end_s - t_begin_s; }
};

// The still-ness of each sample against the initial static interval
// (1 = as still as it), accelerometers and gyros apart.
struct StillnessScores {
  std::vector<float> acc, gyro;
  int window = 0;  // samples
  double initial_acc_var = 0, initial_gyro_var = 0;
};
StillnessScores ComputeStillness(const ImuSamples& s, double window_s, double initial_static_s);

// Poses at threshold multiple `threshold`: runs of still samples at least
// min_s long (the first may start at sample 0).
std::vector<StaticPose> FindStaticPoses(const ImuSamples& s, const StillnessScores& scores, double threshold,
                                        double min_s);

// The pose of samples [begin, end): its means without its spikes.
StaticPose PoseOf(const ImuSamples& s, int64_t begin, int64_t end);

// How long the log is still from its start. A sliding window of window_s
// is compared with the window after the first (one window is allowed for the
// hand to settle): still until some window's mean departs from it by more
// than acc_limit in an accelerometer or rate_limit in a gyro (data units),
// the time of that window's last sample (a sharp turn's start, within a few
// samples).
// A tilt shows in the accelerometers, a turn about the vertical in the gyros.
struct StillStart {
  double still_s = 0;       // from the first sample; the log's length when it never departs
  bool departs = false;     // false: still to the end
  bool gyro = false;        // which sensor departed first
  int axis = 0;             // and which of its axes
  double departure = 0;     // by how much (data units)
};
StillStart FindStillStart(const ImuSamples& s, double window_s, double acc_limit, double rate_limit);

// The data's median sample interval, s.
double MedianInterval_s(const std::vector<double>& t_s);

}  // namespace gyrocal
