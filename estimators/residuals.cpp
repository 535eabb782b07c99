#include "estimators/residuals.h"

namespace gyrocal {

ceres::CostFunction* StationMeanResidual::Create(const Eigen::Vector3d& omega_RA_deg_h,
                                                 const ModelConditions& conditions, double measured_deg_h,
                                                 double sigma_deg_h) {
  return new ceres::AutoDiffCostFunction<StationMeanResidual, 1, kSfSize, kBiasSize, kMisSize>(
      new StationMeanResidual(omega_RA_deg_h, conditions, measured_deg_h, sigma_deg_h));
}

}  // namespace gyrocal
