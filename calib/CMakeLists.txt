# gyrocal::calib: the model core, in memory. Units, frames, the forward model
# and its inverse, the parameter and noise-term tables, the noise terms and
# their Allan variances, plans and specs as values, simulation, bins, and the
# acceptance judgement. No file formats (io/) and no solver (estimators/).
gyrocal_library(calib PRECOMPILE <Eigen/Geometry> SOURCES
  accept.cpp
  frames.cpp
  frozen.cpp
  imu.cpp
  kinematics.cpp
  noise.cpp
  observations.cpp
  outliers.cpp
  progress_hook.cpp
  output_kind.cpp
  params.cpp
  plausibility.cpp
  plan.cpp
  pose_detection.cpp
  rng.cpp
  segmentation.cpp
  samples.cpp
  simulate.cpp
  simulate_imu.cpp
  spec.cpp
  saturation.cpp
  time_checks.cpp
  thermal.cpp
  triad.cpp
)
target_link_libraries(gyrocal_calib PUBLIC Eigen3::Eigen)
