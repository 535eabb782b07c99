// The gyro's thermal lag behind the chamber: the filter against closed forms
// and a fine independent integration, the bins' filter against the
// simulated gyro's own temperature, the fit of a chamber's log (the lag and
// bias_Tdot recovered, sigmas honest over seeds), and the diagnosis of a
// chamber's temperature logged as the sensor's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calib/error.h"
#include "calib/simulate.h"
#include "calib/thermal_lag.h"
#include "estimators/campaign.h"
#include "estimators/fit_checks.h"
#include "estimators/thermal_lag_fit.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

// Forward Euler at 1 ms: an integration independent of the closed form.
LagPiece EulerPiece(double x0, double u0, double r, double D, double tau) {
  const double h = 1e-3;
  const int n = static_cast<int>(std::lround(D / h));
  double x = x0, s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double xm = x + 0.5 * h * (u0 + r * i * h - x) / tau;  // midpoint of the step, for the means
    s += xm;
    s2 += xm * xm;
    x += h * (u0 + r * (i + 0.5) * h - xm) / tau;
  }
  LagPiece p;
  p.mean_C = s / n;
  p.rms_C = std::sqrt(std::max(0.0, s2 / n - p.mean_C * p.mean_C));
  p.end_C = x;
  p.dTdt_C_per_min = 60 * (x - x0) / D;
  return p;
}

TEST(ThermalLag, PieceMatchesClosedFormsAndIntegration) {
  // A step of 10 degC held for one time constant: 10 (1 - 1/e) at the end,
  // mean 10 / e over it.
  const LagPiece step = LaggedPiece(0.0, 10.0, 0.0, 100.0, 100.0);
  EXPECT_NEAR(step.end_C, 6.321206, 1e-6);
  EXPECT_NEAR(step.mean_C, 3.678794, 1e-6);
  // A steady ramp (the gyro started at its steady lag r tau behind): it stays
  // r tau behind, 1 degC/min * 480 s = 8 degC, and moves at the ramp's rate.
  const LagPiece ramp = LaggedPiece(-8.0, 0.0, 1.0 / 60, 600.0, 480.0);
  EXPECT_NEAR(ramp.end_C, 10.0 - 8.0, 1e-9);
  EXPECT_NEAR(ramp.mean_C, 5.0 - 8.0, 1e-9);
  EXPECT_NEAR(ramp.dTdt_C_per_min, 1.0, 1e-12);
  EXPECT_NEAR(ramp.rms_C, 10.0 / std::sqrt(12.0), 1e-9);
  // A ramp starting from rest, and a short bin: the integration agrees.
  for (const auto& [x0, r, D] : {std::array<double, 3>{0, 1.0 / 60, 900}, {3, -0.5 / 60, 6}, {1, 0, 60}}) {
    const LagPiece a = LaggedPiece(x0, 0.0, r, D, 480.0), b = EulerPiece(x0, 0.0, r, D, 480.0);
    EXPECT_NEAR(a.end_C, b.end_C, 1e-6);
    EXPECT_NEAR(a.mean_C, b.mean_C, 1e-6);
    EXPECT_NEAR(a.rms_C, b.rms_C, 1e-5);
  }
  // No lag: the chamber's own line.
  const LagPiece none = LaggedPiece(5.0, 2.0, 0.1, 60.0, 0.0);
  EXPECT_DOUBLE_EQ(none.end_C, 8.0);
  EXPECT_DOUBLE_EQ(none.mean_C, 5.0);
}

Plan ChamberPlan() { return ReadPlan(kSource + "/testplans/thermal_chamber.yaml"); }
Spec LagTruth() { return ReadSpec(kSource + "/data/specs/nav_fog_lag.yaml"); }

Observations Simulate(const Plan& plan, uint64_t seed, bool noise = true) {
  SimulateOptions sim;
  sim.seed = seed;
  sim.noise = noise;
  return SimulateObservations(LagTruth(), plan, sim, ObservationOptions{});
}

// The bins' filter of the chamber's bins against the simulated gyro's own
// temperature, sample by sample, cut into the same bins: the lag's
// discretisation at bin resolution (60 s bins, 480 s lag).
TEST(ThermalLag, BinsFilterMatchesTheGyrosTemperature) {
  const Plan chamber = ChamberPlan();
  Plan sensor = chamber;
  sensor.temperature_source = TemperatureSource::kSensor;
  const Observations c = Simulate(chamber, 1, false);
  ObservationOptions every_station_cut;
  every_station_cut.temp_constant_C = 0.0;
  SimulateOptions sim;
  sim.noise = false;
  const Observations g = SimulateObservations(LagTruth(), sensor, sim, every_station_cut);
  ASSERT_EQ(c.bins.size(), g.bins.size());
  const std::vector<Bin> lagged = LaggedBins(c.bins, 480.0);
  double worst_T = 0, worst_rate = 0;
  for (size_t i = 0; i < lagged.size(); ++i) {
    worst_T = std::max(worst_T, std::abs(lagged[i].temp_mean_C - g.bins[i].temp_mean_C));
    worst_rate = std::max(worst_rate, std::abs(lagged[i].dTdt_C_per_min - g.bins[i].dTdt_C_per_min));
  }
  std::printf("worst bin: %.2g degC, %.2g degC/min\n", worst_T, worst_rate);
  // Measured 4e-6 degC and 2.4e-4 degC/min; bias_T1 0.004 deg/h/degC makes 1e-4 degC 4e-7 deg/h.
  EXPECT_LT(worst_T, 1e-4);
  EXPECT_LT(worst_rate, 2e-3);
}

// The misalignment, which the chamber plan (IA up only) cannot see, is
// fixed at its true 0 as a lab that knows its fixture would: held unknown,
// its share (docs/fit.md, held terms) would move bias_Tdot by 0.02
// deg/h/(degC/min) and hide the lag's share these tests look at.
CampaignFit FitRun(const Plan& plan, Observations obs, bool accept_misfit = false) {
  CampaignInputs in;
  in.plan = &plan;
  in.accept_misfit = accept_misfit;
  for (const char* key : {"theta_x_mrad", "theta_y_mrad"}) {
    in.options.terms[ParamIndex(key)].mode = TermMode::kFixed;
    in.options.terms[ParamIndex(key)].value = 0.0;
  }
  std::vector<Observations> runs;
  runs.push_back(std::move(obs));
  return FitCampaign(in, std::move(runs));
}

double Z(const Spec& fitted, const Spec& truth, const std::string& key) {
  const Estimate& e = fitted.Param(key);
  return (e.value - truth.Param(key).value) / e.sigma.value_or(NAN);
}

TEST(ThermalLag, ChamberLogRecoversTheLagAndTdot) {
  const Plan plan = ChamberPlan();
  const CampaignFit fit = FitRun(plan, Simulate(plan, 4801));
  ASSERT_TRUE(fit.converged) << fit.solver_report;
  ASSERT_TRUE(fit.spec.thermal_lag);
  const Estimate& lag = *fit.spec.thermal_lag;
  ASSERT_TRUE(lag.sigma);
  const Spec truth = LagTruth();
  std::printf("lag %.1f +/- %.1f s, bias_Tdot %.4f +/- %.4f\n", lag.value, *lag.sigma,
              fit.spec.Param("bias_Tdot_deg_h_per_C_min").value, *fit.spec.Param("bias_Tdot_deg_h_per_C_min").sigma);
  EXPECT_LT(std::abs(lag.value - 480.0), 2 * *lag.sigma) << lag.value << " +/- " << *lag.sigma;
  EXPECT_LT(*lag.sigma, 100.0);
  EXPECT_LT(std::abs(Z(fit.spec, truth, "bias_Tdot_deg_h_per_C_min")), 2.0);
  EXPECT_LT(std::abs(Z(fit.spec, truth, "bias_T1_deg_h_per_C")), 2.0);
  // The lag is in the covariance, next to the terms it correlates with.
  ASSERT_TRUE(fit.spec.covariance);
  EXPECT_EQ(fit.spec.covariance->parameters.back(), "thermal_lag_s");
  for (const std::string& w : SpecWarnings(fit.spec)) EXPECT_EQ(w.find("chamber"), std::string::npos) << w;
}

// 12 seeds: rms z of the lag and of bias_Tdot near 1 (its standard error
// with 12 seeds is about 0.2): the sigmas include the lag's share. 20 seeds
// gave 0.84 and 0.85 (docs/fit.md).
TEST(ThermalLag, SigmasMatchTheScatterOverSeeds) {
  const Plan plan = ChamberPlan();
  const Spec truth = LagTruth();
  double z2_lag = 0, z2_tdot = 0;
  const int seeds = 12;
  for (int s = 0; s < seeds; ++s) {
    const CampaignFit fit = FitRun(plan, Simulate(plan, 9100 + s));
    ASSERT_TRUE(fit.converged && fit.spec.thermal_lag && fit.spec.thermal_lag->sigma);
    z2_lag += std::pow((fit.spec.thermal_lag->value - 480.0) / *fit.spec.thermal_lag->sigma, 2) / seeds;
    z2_tdot += std::pow(Z(fit.spec, truth, "bias_Tdot_deg_h_per_C_min"), 2) / seeds;
  }
  std::printf("rms z over %d seeds: thermal_lag_s %.2f, bias_Tdot %.2f\n", seeds, std::sqrt(z2_lag), std::sqrt(z2_tdot));
  EXPECT_GT(std::sqrt(z2_lag), 0.6);
  EXPECT_LT(std::sqrt(z2_lag), 1.4);
  EXPECT_GT(std::sqrt(z2_tdot), 0.6);
  EXPECT_LT(std::sqrt(z2_tdot), 1.4);
}

// The chamber's log fitted as the sensor's: refused, naming the mistake,
// the lag and the key; with accept_misfit written with the warning.
TEST(ThermalLag, ChamberLogCalledTheSensorsIsRefused) {
  const Plan chamber = ChamberPlan();
  Plan sensor = chamber;
  sensor.temperature_source = TemperatureSource::kSensor;
  const Observations obs = Simulate(chamber, 4801);
  try {
    FitRun(sensor, obs);
    ADD_FAILURE() << "not refused";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("temp_C looks like the chamber's temperature"), std::string::npos) << what;
    EXPECT_NE(what.find("temperature: {source: chamber}"), std::string::npos) << what;
    EXPECT_NE(what.find("--accept-misfit"), std::string::npos) << what;
  }
  const CampaignFit written = FitRun(sensor, obs, true);
  ASSERT_TRUE(written.converged);
  bool warned = false;
  for (const std::string& w : SpecWarnings(written.spec))
    warned = warned || w.find("temp_C looks like the chamber's temperature") != std::string::npos;
  EXPECT_TRUE(warned);
}

// The sensor's own temperature in the log: never refused (the diagnosis
// needs chi2 beyond its 99.9% point first).
TEST(ThermalLag, SensorLogIsNotRefused) {
  Plan sensor = ChamberPlan();
  sensor.temperature_source = TemperatureSource::kSensor;
  const Spec truth = LagTruth();
  for (int s = 0; s < 3; ++s) {
    const CampaignFit fit = FitRun(sensor, Simulate(sensor, 7700 + s));
    ASSERT_TRUE(fit.converged);
    EXPECT_FALSE(fit.spec.thermal_lag);
    EXPECT_LT(std::abs(Z(fit.spec, truth, "bias_Tdot_deg_h_per_C_min")), 3.5);
  }
}

}  // namespace
}  // namespace gyrocal

namespace gyrocal {
namespace {

// The diagnosis' false-alarm rate on clean sensor logs (docs/fit.md): 200
// seeds, about a minute, so run by hand:
//   build/tests/test_thermal_lag --gtest_also_run_disabled_tests --gtest_filter='*FalseAlarm*'
TEST(ThermalLag, DISABLED_DiagnosisFalseAlarmRate) {
  Plan sensor = ChamberPlan();
  sensor.temperature_source = TemperatureSource::kSensor;
  int refused = 0, beyond = 0;
  const int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    try {
      const CampaignFit fit = FitRun(sensor, Simulate(sensor, 500000 + s));
      if (fit.converged && fit.runs.front().fit.dof > 0 &&
          fit.runs.front().fit.chi2 / fit.runs.front().fit.dof > 1.0 &&
          Chi2BeyondNoise(fit.runs.front().fit.chi2, fit.runs.front().fit.dof))
        ++beyond;
    } catch (const Error& e) {
      ++refused;
      std::printf("seed %d refused: %s\n", 500000 + s, e.what());
    }
  }
  std::printf("clean sensor logs: %d of %d refused, %d more with chi2 beyond the noise\n", refused, seeds, beyond);
  EXPECT_LE(refused, 1);
}

// The diagnosis' detection of a chamber's log called the sensor's (480 s
// lag, docs/fit.md) over seeds, run by hand (about 1.5 s a seed):
//   build/tests/test_thermal_lag --gtest_also_run_disabled_tests --gtest_filter='*DetectionRate*'
TEST(ThermalLag, DISABLED_DiagnosisDetectionRate) {
  const Plan chamber = ChamberPlan();
  Plan sensor = chamber;
  sensor.temperature_source = TemperatureSource::kSensor;
  int refused = 0;
  const int seeds = 10;
  for (int s = 0; s < seeds; ++s) {
    try {
      FitRun(sensor, Simulate(chamber, 4801 + s));
      std::printf("seed %d not refused\n", 4801 + s);
    } catch (const Error& e) {
      ++refused;
    }
  }
  std::printf("chamber logs called the sensor's: %d of %d refused\n", refused, seeds);
  // Measured 9 of 10: seed 4806's lag (325 s) lowers -2 log L by 54
  // against white noise but by 20.7 only against the walk its residuals show.
  EXPECT_GE(refused, seeds - 1);
}

}  // namespace
}  // namespace gyrocal
