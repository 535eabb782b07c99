#include "estimators/small_least_squares.h"

#include <Eigen/SVD>

namespace gyrocal {

bool CovarianceOfJacobian(const Eigen::MatrixXd& J, double min_reciprocal_condition, Eigen::MatrixXd* C) {
  if (!J.allFinite()) return false;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::VectorXd inverse_squared = Eigen::VectorXd::Zero(sv.size());
  const double keep = sv.size() > 0 ? std::sqrt(min_reciprocal_condition) * sv[0] : 0.0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv[i] > 0 && sv[i] >= keep) inverse_squared[i] = 1.0 / (sv[i] * sv[i]);
  *C = svd.matrixV() * inverse_squared.asDiagonal() * svd.matrixV().transpose();
  return true;
}

}  // namespace gyrocal
