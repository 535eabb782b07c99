// The Kalman-filter whitening of long campaigns against the dense matrix:
// the same chi^2 for any residual vector, the same log-determinant, the same
// variances, and (for bins in time order) the same whitened residuals.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "calib/observations.h"
#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/fit.h"
#include "estimators/noise_model.h"
#include "estimators/state_space_whitening.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

NoiseTerms EveryCorrelatingTerm() {
  NoiseTerms t;
  t[kQ_arcsec] = 0.01;
  t[kN_deg_rt_h] = 0.02;
  t[kB_deg_h] = 0.05;
  t[kK_deg_h_rt_h] = 0.03;
  t[kR_deg_h2] = 0.02;
  t[kMarkovSigma_deg_h] = 0.1;
  t[kMarkovTau_s] = 400;
  return t;
}

TEST(StateSpaceWhitening, MatchesTheDenseCholeskyFactor) {
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_rates.yaml");
  const std::vector<Bin> bins = PredictedBins(plan, ObservationOptions{});
  ASSERT_GT(bins.size(), 100u);
  std::vector<std::string> ids;
  for (const auto& st : plan.stations) ids.push_back(st.id);
  const NoiseTerms t = EveryCorrelatingTerm();
  const BinCovariance dense = CovarianceOfBins(bins, t, ids);
  ASSERT_FALSE(dense.structural);  // few bins: the dense form
  Eigen::VectorXd within(bins.size());
  for (size_t i = 0; i < bins.size(); ++i) within(i) = WithinBinVariance_deg_h2(t, bins[i].duration_s);
  const StateSpaceWhitener ss(bins, t, within);
  const Eigen::LLT<Eigen::MatrixXd> llt(dense.full);
  const Eigen::MatrixXd L = llt.matrixL();
  double log_det = 0;
  for (Eigen::Index i = 0; i < L.rows(); ++i) log_det += 2 * std::log(L(i, i));
  EXPECT_NEAR(ss.LogDeterminant(), log_det, 1e-8 * std::abs(log_det));
  for (size_t i = 0; i < bins.size(); ++i) EXPECT_NEAR(ss.variances()(i), dense.full(i, i), 1e-9 * dense.full(i, i));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd e(bins.size());
  for (Eigen::Index i = 0; i < e.size(); ++i) e(i) = normal(rng);
  const Eigen::VectorXd r_dense = L.triangularView<Eigen::Lower>().solve(e);
  const Eigen::VectorXd r_ss = ss.Apply(e);
  EXPECT_NEAR((r_ss - r_dense).norm(), 0.0, 1e-8 * r_dense.norm());
  // The adjoint: w' C w2 for two weight vectors.
  Eigen::VectorXd w(bins.size()), w2(bins.size());
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    w(i) = normal(rng);
    w2(i) = normal(rng);
  }
  const double exact = w.dot(dense.full * w2);
  EXPECT_NEAR(ss.Adjoint(w).dot(ss.Adjoint(w2)), exact, 1e-8 * std::sqrt(w.dot(dense.full * w) * w2.dot(dense.full * w2)));
}

// Past the dense limit the fit and plan check use the filter: 20000
// stations with a Gauss-Markov term and flicker go through in seconds.
TEST(StateSpaceWhitening, LongCampaignsFitWithCorrelatedNoise) {
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_rates.yaml");
  ObservationOptions options;
  options.bin_s = 2;  // the ramps in 2 s bins: past the dense limit
  const std::vector<Bin> bins = PredictedBins(plan, options);
  ASSERT_GT(bins.size(), static_cast<size_t>(kMaxDenseBins));
  Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const NoiseTerms t = EveryCorrelatingTerm();
  for (int k = 0; k < kNoiseSize; ++k) spec.noise[k].value = t.value[k];
  const auto t0 = std::chrono::steady_clock::now();
  const PlanCheck structural = CheckPlan(plan, spec, options);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  ASSERT_TRUE(structural.sigma[ParamIndex("eps_K_ppm")]);
  // Longer bins (dense) see the same noise: the bias sigma agrees within a
  // few percent (the bins differ only in length).
  const PlanCheck dense = CheckPlan(plan, spec, ObservationOptions{});
  EXPECT_NEAR(*structural.sigma[ParamIndex("bias_deg_h")] / *dense.sigma[ParamIndex("bias_deg_h")], 1.0, 0.05);
  // And a fit of simulated data in those bins: converged, eps_K and bias
  // within 4 sigma of the truth, sigmas as plan check predicts.
  spec.Param("theta_x_mrad").value = spec.Param("theta_y_mrad").value = 0;  // not determined here
  SimulateOptions sim;
  sim.seed = 11;
  const Observations obs = SimulateObservations(spec, plan, sim, options);
  Spec nominal;
  nominal.noise = spec.noise;
  const FitResult f = FitBins(plan, obs.bins, &nominal, plan.T_ref_C, units::DegSToDegH(FullScaleFor_deg_s(plan, &nominal)),
                              FitOptions{});
  ASSERT_TRUE(f.converged) << f.solver_report;
  for (const char* key : {"eps_K_ppm", "bias_deg_h"}) {
    const int k = ParamIndex(key);
    ASSERT_TRUE(f.sigma[k]);
    const double value = f.blocks.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model;
    EXPECT_NEAR(value, spec.parameters[k].value, 4 * *f.sigma[k]) << key;
    EXPECT_NEAR(*f.sigma[k] / *structural.sigma[k], 1.0, 0.1) << key;
  }
}

}  // namespace
}  // namespace gyrocal
