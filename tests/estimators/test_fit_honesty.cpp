// Honest sigmas under coloured noise: over a few seeds, the normalized errors
// (estimate - truth) / sigma of the core terms have rms near 1 with white,
// Gauss-Markov and flicker noise, with and without the nominal noise terms.
// Flicker comes from the independent FFT generator (tests/independent_noise.h),
// not the simulator's own processes. A random walk the Allan station misses
// is carried from the bins' residuals. bench/fit_honesty runs 200 seeds.
#include <gtest/gtest.h>

#include <cmath>

#include "fit_fixtures.h"
#include "independent_noise.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

struct Rms {
  double bias = 0, pooled = 0;
};

// rms of z over `seeds` runs of the acceptance campaign (which has an Allan
// station: without a nominal the fit takes its noise model from it).
Rms NormalizedErrors(const std::string& noise, bool with_nominal, int seeds) {
  Spec truth = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  testing::SetHonestyNoise(noise, &truth);
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  Rms rms;
  for (int s = 1; s <= seeds; ++s) {
    const CampaignFit fit =
        testing::SimulateAndFitCampaign(truth, plan, 61000 + s, with_nominal ? &nominal : nullptr, true);
    EXPECT_TRUE(fit.converged) << fit.solver_report;
    if (!fit.converged) continue;
    for (int k = 0; k < kNumCoreParams; ++k) {
      const Estimate& e = fit.spec.parameters[k];
      const double z2 = std::pow((e.value - truth.parameters[k].value) / *e.sigma, 2);
      rms.pooled += z2 / (seeds * kNumCoreParams);
      if (k == ParamIndex("bias_deg_h")) rms.bias += z2 / seeds;
    }
  }
  rms.bias = std::sqrt(rms.bias);
  rms.pooled = std::sqrt(rms.pooled);
  return rms;
}

// 12 seeds: the bias' rms has a standard error near 0.2, the pooled one
// (48 errors) near 0.1. The noise model of each bin alone gave the bias an
// rms of 2.3 under this flicker.
void ExpectHonest(const std::string& noise, bool with_nominal) {
  const Rms r = NormalizedErrors(noise, with_nominal, 12);
  EXPECT_GT(r.bias, 0.55) << noise << (with_nominal ? " with" : " without") << " nominal";
  EXPECT_LT(r.bias, 1.5) << noise << (with_nominal ? " with" : " without") << " nominal";
  EXPECT_GT(r.pooled, 0.7) << noise << (with_nominal ? " with" : " without") << " nominal";
  EXPECT_LT(r.pooled, 1.3) << noise << (with_nominal ? " with" : " without") << " nominal";
}

TEST(FitHonesty, WhiteNoise) {
  ExpectHonest("white", true);
  ExpectHonest("white", false);
}

TEST(FitHonesty, GaussMarkovNoise) {
  ExpectHonest("markov", true);
  ExpectHonest("markov", false);
}

TEST(FitHonesty, FlickerNoise) {
  ExpectHonest("flicker", true);
  ExpectHonest("flicker", false);
}

// A rate random walk (K 0.1 deg/h/sqrt(h), crossing the white line near
// 620 s) that the acceptance campaign's 30 min Allan station does not show:
// the bins' residuals put K into the noise model, so the bias sigma is the
// truth's own (plan check's bound, the inverse Fisher information of the
// bins under the true N and K: 0.0323 deg/h) within a factor: 0.050 and
// 0.040 deg/h. When only B was looked for, these seeds kept the white model
// (the drift station, where the walk shows most, was taken for a fault)
// with a bias sigma of 0.011 deg/h and errors of 8 and 11 sigma.
TEST(FitHonesty, RandomWalkTheAllanStationMissesIsCarried) {
  Spec truth = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  testing::SetHonestyNoise("rw", &truth);
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  const double bound = *CheckPlan(plan, truth, ObservationOptions{}).sigma[ParamIndex("bias_deg_h")];
  EXPECT_NEAR(bound, 0.0323, 0.0005);
  for (uint64_t seed : {500003u, 500018u}) {
    const CampaignFit fit = testing::SimulateAndFitCampaign(truth, plan, seed, nullptr, false);
    ASSERT_TRUE(fit.converged) << fit.solver_report;
    const std::string& used = fit.runs.front().fit.noise_model;
    EXPECT_NE(used.find("; K = "), std::string::npos) << "seed " << seed << ": " << used;
    const double sigma = *fit.spec.Param("bias_deg_h").sigma;
    EXPECT_GT(sigma, 0.7 * bound) << "seed " << seed;
    EXPECT_LT(sigma, 2.0 * bound) << "seed " << seed;
  }
}

// A random walk's slow drift on the long ramps is partly a lag's shape:
// against white noise alone a lag of 3795 s lowered chi2 by 95.7 on this
// seed and the thermal lag's diagnosis refused the clean log (temp_C is
// the gyro's own). Against the walk the residuals show (each model at its
// best K, plain likelihood) the lag gains 14.2, under the 25 asked: the
// fit is written, with K in its noise model.
TEST(FitHonesty, RandomWalkOnTheRampsIsNotTakenForALag) {
  Spec truth = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  testing::SetHonestyNoise("rw", &truth);
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  CampaignFit fit;
  ASSERT_NO_THROW(fit = testing::SimulateAndFitCampaign(truth, plan, 500027, nullptr, false));
  ASSERT_TRUE(fit.converged) << fit.solver_report;
  EXPECT_FALSE(fit.spec.thermal_lag);
  for (const std::string& w : SpecWarnings(fit.spec))
    EXPECT_EQ(w.find("temp_C looks like the chamber's temperature"), std::string::npos) << w;
}

// The FFT generator itself: its Allan deviation is flat at 0.664 B (Annex C)
// from 1 s to a tenth of the record, to a few percent.
TEST(FitHonesty, IndependentFlickerHasTheAnnexCFloor) {
  const double B = 0.05, fs = 10;
  const std::vector<double> x = testing::FlickerNoise_deg_h(B, 400000, fs, 5);
  double sum = 0;
  int n = 0;
  for (int64_t m : {10, 30, 100, 300, 1000, 3000}) {
    double s2 = 0;
    for (size_t i = 0; i + 2 * m <= x.size(); i += static_cast<size_t>(m)) {  // non-overlapping means
      double a = 0, b = 0;
      for (int64_t j = 0; j < m; ++j) {
        a += x[i + j];
        b += x[i + m + j];
      }
      s2 += std::pow((b - a) / m, 2) / 2;
      ++n;
    }
    sum += s2;
  }
  EXPECT_NEAR(std::sqrt(sum / n), 0.664 * B, 0.08 * 0.664 * B);
}

}  // namespace
}  // namespace gyrocal
