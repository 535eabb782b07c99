// Warnings that mean something: white-noise records a model fits exactly
// give no misfit warning, and a real misfit and real flicker are still
// named. The white seeds are ones the former rule (a tau missed beyond
// twice its 68% bound) warned on; bench/warning_rates.cpp measures the
// rates per shipped plan (docs/fit.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "calib/rng.h"
#include "calib/simulate.h"
#include "calib/triad.h"
#include "estimators/allan_analysis.h"
#include "estimators/campaign.h"
#include "estimators/noise_fit.h"
#include "independent_noise.h"
#include "io/plan_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

// White rate noise N (deg/sqrt(h)) at fs, plus a rate random walk K
// (deg/h/sqrt(h)): the sample sd is N 60 sqrt(fs) deg/h, the walk's step
// K 60 / sqrt(fs) deg/h (K^2 tau / 3 in Allan variance, tau in hours).
std::vector<double> WhitePlusWalk_deg_h(double N, double K, double fs, size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  const double white = N * 60.0 * std::sqrt(fs), step = K * 60.0 / std::sqrt(fs);
  double walk = 0;
  for (double& v : x) {
    v = white * rng.Normal() + walk;
    walk += step * rng.Normal();
  }
  return x;
}

AllanAnalysis Analyse(std::vector<double> x, double fs) {
  AllanAnalysisOptions o;
  o.source = "white";
  o.threads = 1;
  const size_t n = x.size();
  x.push_back(0.0);  // the room at x[n] that AnalyseAllan(double*, n) writes the phase's last point to
  return AnalyseAllan(x.data(), n, 1.0 / fs, o);
}

// 20 min at 200 Hz of white noise (a MEMS triad's Allan station): N alone
// fits it, and no tau is named.
TEST(FalseAlarms, WhiteAllanRecordIsNotNamed) {
  for (uint64_t seed : {2u, 3u, 13u, 17u, 23u}) {
    const AllanAnalysis a = Analyse(WhitePlusWalk_deg_h(0.3, 0, 200, 240000, seed), 200);
    EXPECT_EQ(a.check.missed, 0) << "seed " << seed << ": " << a.check.MissedText();
    EXPECT_TRUE(a.warnings.empty()) << "seed " << seed << ": " << a.warnings.front();
    EXPECT_DOUBLE_EQ(a.sigma_inflation, 1.0);
  }
}

// The same white model against a record with a random walk that crosses
// the white line near 60 s: the long taus lie far above it, and are named.
TEST(FalseAlarms, AllanMisfitIsStillNamed) {
  const AllanAnalysis white = Analyse(WhitePlusWalk_deg_h(0.3, 0, 200, 240000, 3), 200);
  const AllanAnalysis walk = Analyse(WhitePlusWalk_deg_h(0.3, 30, 200, 240000, 3), 200);
  // The walk's own points, with their edf, against the white record's fit.
  const NoiseModelCheck check = CheckNoiseModel(walk.adev, 1.0, white.fit);
  EXPECT_GE(check.missed, 3) << check.MissedText();
  EXPECT_GT(check.taus.back().data_deg_h, 2 * check.taus.back().model_deg_h);
}

// One gyro (z) of the triad rate table: 36 stations, no Allan station.
struct GyroRun {
  Plan plan;
  Spec truth;
};

GyroRun TriadRateTableGyro(double B_deg_h) {
  GyroRun g{GyroPlan(ReadPlan(kSource + "/testplans/triad_rate_table.yaml"), 2), Spec{}};
  g.truth.Param("eps_K_ppm").value = 400;
  g.truth.Param("bias_deg_h").value = 40;
  g.truth.Param("theta_x_mrad").value = -1.5;
  g.truth.Param("theta_y_mrad").value = -2.5;
  g.truth.noise[kN_deg_rt_h].value = 0.3;
  g.truth.noise[kB_deg_h].value = B_deg_h;
  return g;
}

CampaignFit Fit(const GyroRun& g, uint64_t seed) {
  SimulateOptions o;
  o.seed = seed;
  std::vector<Observations> runs;
  runs.push_back(SimulateObservations(g.truth, g.plan, o, ObservationOptions{}));
  CampaignInputs in;
  in.plan = &g.plan;
  in.options.terms = g.plan.fit_terms;
  return FitCampaign(in, std::move(runs));
}

bool FlickerFromResiduals(const CampaignFit& f) {
  return f.runs.front().fit.noise_model.find("from the bins' residuals") != std::string::npos;
}

// The white model's bound on the bias: the mean of every sample the bins
// use (each station less its settle time), N 60 / sqrt(T_s) deg/h. The
// plan's stations come in +/- rate pairs at each attitude, so the other
// parameters do not take from it.
double WhiteBiasBound_deg_h(const Plan& plan, double N_deg_rt_h) {
  double T_s = 0;
  for (const Station& st : plan.stations) T_s += st.duration_s - st.settle_s;
  return N_deg_rt_h * 60.0 / std::sqrt(T_s);
}

// Flicker of B 8 deg/h (crossing the white line near 12 s) is still found
// in the bins' residuals, and the bias sigma carries it.
TEST(FalseAlarms, TriadGyroFlickerIsStillFound) {
  const GyroRun g = TriadRateTableGyro(8);
  for (uint64_t seed : {515u, 516u}) {
    const CampaignFit fit = Fit(g, seed);
    ASSERT_TRUE(fit.converged) << fit.solver_report;
    EXPECT_TRUE(FlickerFromResiduals(fit)) << "seed " << seed << ": " << fit.runs.front().fit.noise_model;
    EXPECT_GT(*fit.spec.Param("bias_deg_h").sigma, 1.5 * WhiteBiasBound_deg_h(g.plan, 0.3)) << "seed " << seed;
  }
}

// A short still record (an IMU's initial interval: 40 s at 100 Hz) of white
// noise and a flicker floor: its last octaves lie above the white line, as
// a floor's or a rate random walk's would. Their slope, which tells the two
// apart, needs more octaves than the record has: no rise term (K, R) may
// take a value there, and each term the curve does not show has its bound.
// N 0.3 deg/sqrt(h) (180 deg/h a sample at 100 Hz) and B 10 deg/h: the
// floor 6.6 deg/h meets the white line near 8 s, the record's last octave.
std::vector<double> ShortStill_deg_h(uint64_t seed) {
  const double fs = 100;
  const size_t n = 4000;
  const std::vector<double> flicker = testing::FlickerNoise_deg_h(10.0, n, fs, seed + 1000);
  Rng rng(seed);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = 0.3 * 60 * std::sqrt(fs) * rng.Normal() + flicker[i];
  return x;
}

TEST(ShortRecordNoise, ARiseThatAFloorFitsAlikeIsNoTermsValue) {
  int rises = 0, ambiguous = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const AllanAnalysis a = Analyse(ShortStill_deg_h(seed), 100);
    const bool rise = !a.fit.terms[kK_deg_h_rt_h].undetermined || !a.fit.terms[kR_deg_h2].undetermined;
    rises += rise;
    if (a.fit.alternative.find("too few octaves") != std::string::npos) {
      ++ambiguous;
      const std::array<Estimate, kNoiseSize> t = NoiseTermsWithBounds(a.fit);
      EXPECT_TRUE(t[kK_deg_h_rt_h].upper_bound_k2) << seed;
      EXPECT_TRUE(t[kB_deg_h].upper_bound_k2) << seed;
    }
  }
  // Of these 40 seeds, a rise took a value in 4 before a floor alike was
  // asked for (a 5% test on a shape it cannot tell); seed 12's last octaves
  // rise as only K fits (chi2 8.1 against 24 for N alone).
  EXPECT_LE(rises, 1);
  EXPECT_GE(ambiguous, 2);
}

}  // namespace
}  // namespace gyrocal
