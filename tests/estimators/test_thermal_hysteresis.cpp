// The thermal hysteresis figure (heating against cooling at equal
// temperature) on simulated ramps with a known D_Tdot.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "estimators/fitted_spec.h"
#include "estimators/thermal_hysteresis.h"
#include "fit_fixtures.h"
#include "io/plan_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;

// testplans/thermal_ramp.yaml ramps +1 then -1 degC/min over 5..45 degC;
// the truth's D_Tdot is 0.8 deg/h per degC/min, so the heating ramp reads
// 0.8 * (1 - (-1)) = 1.6 deg/h above the cooling one at every temperature.
constexpr double kModelPart_deg_h = 1.6;

// The all-terms gyro with an ideal scale factor: a static ramp cannot
// determine the scale-factor terms, which would otherwise scale the bias
// terms the fit gives by 1 / (1 + 1e-6 eps_K).
Spec RampTruth() {
  Spec truth = testing::AllTermsTruth(kSource);
  for (size_t k = 0; k < kParams.size(); ++k)
    if (kParams[k].block == Block::kScaleFactor) truth.parameters[k].value = 0.0;
  return truth;
}

TEST(ThermalHysteresis, NoiseFreeRampsGiveTwiceDTdotTimesTheRate) {
  TempDir dir;
  const Spec truth = RampTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  const FitResult f = testing::SimulateAndFit(truth, plan, 1, &nominal, dir.File("d.csv"), false);
  ASSERT_TRUE(f.converged);
  const HysteresisFigure& h = f.hysteresis;
  ASSERT_TRUE(h.ramps);
  ASSERT_TRUE(h.available) << h.why_not;
  EXPECT_NEAR(h.heating_rate_C_per_min, 1.0, 1e-9);
  EXPECT_NEAR(h.cooling_rate_C_per_min, -1.0, 1e-9);
  EXPECT_NEAR(h.measured_deg_h, kModelPart_deg_h, 1e-6);
  ASSERT_TRUE(h.model_available);
  EXPECT_NEAR(h.model_deg_h, kModelPart_deg_h, 1e-6);
  EXPECT_NEAR(h.beyond_model_deg_h, 0.0, 1e-6);
  EXPECT_GT(h.T_lo_C, 5.0);
  EXPECT_LT(h.T_hi_C, 45.0);
}

TEST(ThermalHysteresis, NoisyRampsGiveTheFigureWithinItsSigma) {
  TempDir dir;
  const Spec truth = RampTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  const FitResult f = testing::SimulateAndFit(truth, plan, 7, &nominal, dir.File("d.csv"));
  ASSERT_TRUE(f.converged);
  const HysteresisFigure& h = f.hysteresis;
  ASSERT_TRUE(h.available) << h.why_not;
  // White noise N = 0.6 deg/sqrt(h) at 100 Hz is 360 deg/h per sample; each
  // ramp's mean over at most 2395 s of samples has 360 / sqrt(239500) =
  // 0.7356 deg/h, their difference sqrt(2) times it, 1.040 deg/h, a little
  // more for the bins the common temperatures leave out.
  EXPECT_GT(h.measured_sigma_deg_h, 1.040);
  EXPECT_LT(h.measured_sigma_deg_h, 1.10);
  EXPECT_LT(std::abs(h.measured_deg_h - kModelPart_deg_h), 3 * h.measured_sigma_deg_h);
  EXPECT_LT(std::abs(h.model_deg_h - kModelPart_deg_h), 3 * h.model_sigma_deg_h);
  EXPECT_LT(std::abs(h.beyond_model_deg_h), 3 * h.beyond_model_sigma_deg_h);
}

// The spec's figure takes D_Tdot's part from the spec's own bias_Tdot, with
// every share of its sigma (the held terms', the noise model's): it took
// the run's first fit's sigma, 2-4 times smaller than the spec's.
TEST(ThermalHysteresis, TheSpecsModelPartHasTheSpecsSigma) {
  TempDir dir;
  const Spec truth = RampTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  std::vector<RunFit> runs(1);
  runs[0].fit = testing::SimulateAndFit(truth, plan, 7, &nominal, dir.File("d.csv"));
  const HysteresisFigure& h = runs[0].fit.hysteresis;
  ASSERT_TRUE(h.available && h.model_available) << h.why_not;
  Spec spec;
  Estimate& tdot = spec.Param("bias_Tdot_deg_h_per_C_min");
  tdot.value = 0.75, tdot.sigma = 0.2;  // the campaign's, wider than the run's
  RecordThermalHysteresis(runs, &spec);
  ASSERT_EQ(spec.extra.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(spec.extra[0].second);
  const double dr = h.heating_rate_C_per_min - h.cooling_rate_C_per_min;  // 2 degC/min
  EXPECT_NEAR(j["model_deg_h"]["value"].get<double>(), 0.75 * dr, 1e-12);
  EXPECT_NEAR(j["model_deg_h"]["sigma"].get<double>(), 0.2 * std::abs(dr), 1e-12);
}

TEST(ThermalHysteresis, NoFigureWithoutBothRamps) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_soak.yaml");
  const FitResult f = testing::SimulateAndFit(truth, plan, 3, &nominal, dir.File("d.csv"));
  EXPECT_FALSE(f.hysteresis.ramps);
  EXPECT_FALSE(f.hysteresis.available);
}

}  // namespace
}  // namespace gyrocal
