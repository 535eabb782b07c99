// residuals.h: Ceres residuals over the one forward model (calib/model.h).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include "calib/model.h"

namespace gyrocal {

// A station (or bin) mean of the gyro output against the model:
//
//   r = (w_meas_deg_h - Output_deg_h(sf, bias, mis; omega_RA, T, dT/dt)) / sigma_deg_h
//
// omega_RA_deg_h is the mean case rate over the samples used; sigma_deg_h
// the 1-sigma of the measured mean, so r is whitened.
struct StationMeanResidual {
  StationMeanResidual(const Eigen::Vector3d& omega_RA_deg_h, const ModelConditions& conditions,
                      double measured_deg_h, double sigma_deg_h)
      : omega_RA_deg_h_(omega_RA_deg_h),
        conditions_(conditions),
        measured_deg_h_(measured_deg_h),
        sigma_deg_h_(sigma_deg_h) {}

  template <typename T>
  bool operator()(const T* sf, const T* bias, const T* mis, T* residual) const {
    residual[0] = (measured_deg_h_ - Output_deg_h(sf, bias, mis, omega_RA_deg_h_, conditions_)) / sigma_deg_h_;
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& omega_RA_deg_h, const ModelConditions& conditions,
                                     double measured_deg_h, double sigma_deg_h);

 private:
  const Eigen::Vector3d omega_RA_deg_h_;
  const ModelConditions conditions_;
  const double measured_deg_h_;
  const double sigma_deg_h_;
};

}  // namespace gyrocal
