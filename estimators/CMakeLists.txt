# gyrocal::estimators: the fits. Residuals, the calibration fit and its
# covariance, plan checks, Allan analysis and the noise-term fit, and the
# fitted spec made of their results. Ceres stays private: residuals.h is
# internal (tests link Ceres themselves to use it). Boost.Math (header-only)
# gives the chi-square quantiles of the Allan confidence intervals.
gyrocal_library(estimators PRECOMPILE <ceres/ceres.h> <Eigen/Dense> <nlohmann/json.hpp> INTERNAL_HEADERS residuals.h solver_log.h imu_fit_detail.h imu_residuals.h SOURCES
  allan.cpp
  allan_analysis.cpp
  allan_covariance.cpp
  campaign.cpp
  data_faults.cpp
  equipment_budget.cpp
  plan_design.cpp
  fit.cpp
  fit_checks.cpp
  fitted_spec.cpp
  noise_fit.cpp
  small_least_squares.cpp
  noise_likelihood.cpp
  noise_model.cpp
  solver_log.cpp
  sensor_lag.cpp
  state_space_whitening.cpp
  thermal_lag_fit.cpp
  thermal_hysteresis.cpp
  imu_fit.cpp
  imu_known_rotations.cpp
  imu_plan_check.cpp
  triad_fit.cpp
)
target_link_libraries(gyrocal_estimators PUBLIC gyrocal::calib
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:Boost::headers> nlohmann_json::nlohmann_json gyrocal_version)
