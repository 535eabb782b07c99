// jacobian_check.h: a cost function's Jacobians against central differences,
// as manif's common_tester.h checks its analytic Jacobians: at a point, every
// column differenced numerically (Richardson's extrapolation of two central
// differences, so the truncation error is O(h^4)) and compared with what
// Evaluate returns.
#pragma once

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace gyrocal::testing {

// One parameter block's values and the size of a typical change of each
// (the unit the comparison is made in: an angle in rad moves by 1e-3, a
// scale factor in ppm by 1e3).
struct Block {
  std::vector<double> values;
  std::vector<double> typical;
};

// Compares dr_i/dp_j * typical_j with its numerical value; an entry fails
// when the difference exceeds tol times the largest scaled entry of row i
// (plus a floor for rows that are all zero).
inline ::testing::AssertionResult JacobianMatchesCentralDifferences(const ceres::CostFunction& cost,
                                                                    std::vector<Block> blocks, double tol = 1e-6) {
  const int m = cost.num_residuals();
  const size_t nb = blocks.size();
  if (cost.parameter_block_sizes().size() != nb) return ::testing::AssertionFailure() << "block count";
  std::vector<const double*> params(nb);
  std::vector<std::vector<double>> jac(nb);
  std::vector<double*> jac_ptr(nb);
  for (size_t b = 0; b < nb; ++b) {
    params[b] = blocks[b].values.data();
    jac[b].assign(static_cast<size_t>(m) * blocks[b].values.size(), 0.0);
    jac_ptr[b] = jac[b].data();
  }
  std::vector<double> r(m), rp(m), rm(m);
  if (!cost.Evaluate(params.data(), r.data(), jac_ptr.data())) return ::testing::AssertionFailure() << "Evaluate";
  auto central = [&](size_t b, size_t j, double h, std::vector<double>* d) {
    const double x = blocks[b].values[j];
    blocks[b].values[j] = x + h;
    cost.Evaluate(params.data(), rp.data(), nullptr);
    blocks[b].values[j] = x - h;
    cost.Evaluate(params.data(), rm.data(), nullptr);
    blocks[b].values[j] = x;
    for (int i = 0; i < m; ++i) (*d)[i] = (rp[i] - rm[i]) / (2 * h);
  };
  // Scaled analytic and numeric Jacobians, row-major over all blocks.
  std::vector<std::vector<double>> A(m), N(m);
  std::vector<std::string> names;
  std::vector<double> d1(m), d2(m);
  for (size_t b = 0; b < nb; ++b)
    for (size_t j = 0; j < blocks[b].values.size(); ++j) {
      const double typ = blocks[b].typical[j];
      const double h = 1e-3 * typ;
      central(b, j, h, &d1);
      central(b, j, h / 2, &d2);
      for (int i = 0; i < m; ++i) {
        A[i].push_back(jac[b][static_cast<size_t>(i) * blocks[b].values.size() + j] * typ);
        N[i].push_back((4 * d2[i] - d1[i]) / 3 * typ);
      }
      names.push_back("block " + std::to_string(b) + " parameter " + std::to_string(j));
    }
  for (int i = 0; i < m; ++i) {
    double row = 1e-12;
    for (double v : N[i]) row = std::max(row, std::abs(v));
    for (size_t k = 0; k < N[i].size(); ++k)
      if (!(std::abs(A[i][k] - N[i][k]) <= tol * row))
        return ::testing::AssertionFailure() << "residual " << i << ", " << names[k] << ": analytic " << A[i][k]
                                             << ", central differences " << N[i][k] << " (scaled; row max " << row
                                             << ")";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace gyrocal::testing
