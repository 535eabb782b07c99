# gyrocal::estimators: the fits. Residuals, the calibration fit and its
# covariance, plan checks, Allan analysis and the noise-term fit, and the
# fitted spec made of their results. Ceres stays private: residuals.h is
# internal (tests link Ceres themselves to use it). So are the pieces a fit's
# sources share among themselves: the IMU fit's detail, and the noise fit's
# taus, term fit, term selector and read-outs (noise_fit.h is its interface).
# Boost.Math (header-only) gives the chi-square quantiles of the Allan
# confidence intervals.
gyrocal_library(estimators PRECOMPILE <ceres/ceres.h> <Eigen/Dense> <nlohmann/json.hpp> INTERNAL_HEADERS residuals.h solver_log.h imu_fit_detail.h imu_residuals.h
    fitted_taus.h allan_term_fit.h term_selector.h allan_read_outs.h SOURCES
  allan.cpp
  allan_analysis.cpp
  allan_covariance.cpp
  allan_read_outs.cpp
  allan_term_fit.cpp
  campaign.cpp
  data_faults.cpp
  equipment_budget.cpp
  plan_design.cpp
  fit.cpp
  fit_checks.cpp
  fitted_spec.cpp
  fitted_taus.cpp
  noise_fit.cpp
  term_selector.cpp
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
