// Term selection: optional terms the gyro lacks are held and reported as
// not significant; terms it has are kept; the sigmas that result sit on the
// Cramer-Rao bound of the true model; --fix and --free are obeyed.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/campaign.h"
#include "estimators/fit.h"
#include "estimators/term_selection.h"
#include "fit_fixtures.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

Plan Campaign() { return ReadPlan(kSource + "/testplans/acceptance_campaign.yaml"); }

// Table I's gyro: the four core terms only, white noise.
Spec CoreOnlyTruth() { return ReadSpec(kSource + "/data/specs/table1_fog.yaml"); }

FitResult SimulateAndSelect(const Spec& truth, const Plan& plan, uint64_t seed, const Spec& nominal,
                            const FitOptions& options = FitOptions{}) {
  SimulateOptions sim;
  sim.seed = seed;
  const Observations obs = SimulateObservations(truth, plan, sim, ObservationOptions{});
  return FitBins(plan, obs.bins, &nominal, plan.T_ref_C, units::DegSToDegH(FullScaleFor_deg_s(plan, &nominal)),
                 options);
}

TEST(TermSelection, TheThresholdIsTheOnePercentPointOfChiSquareOne) {
  // P(chi2_1 > x) = erfc(sqrt(x / 2)).
  EXPECT_NEAR(std::erfc(std::sqrt(kTermTestChi2 / 2)), kTermTestFalseAlarm, 1e-12);
  EXPECT_DOUBLE_EQ(Bound95(-3.0, 2.0), 3.0 + 1.959963984540054 * 2.0);
}

// A gyro without optional terms: each is dropped unless its z passes 2.576,
// which happens for 1% of them; those dropped are held at 0 and keep their
// test. 30 seeds x 7 terms: 2.1 false alarms expected, more than 7 would be
// a rate of 3.3% (P < 0.002 for a 1% test).
TEST(TermSelection, TermsTheGyroLacksAreDroppedAtTheFalseAlarmRate) {
  const Spec truth = CoreOnlyTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  int kept = 0, tested = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const FitResult f = SimulateAndSelect(truth, plan, 7000 + seed, nominal);
    ASSERT_TRUE(f.converged) << f.solver_report;
    for (int k = kNumCoreParams; k < kFirstGParam; ++k) {  // a tactical plan's model has no g-terms
      const TermTest& t = f.tests[k];
      ASSERT_TRUE(t.tested) << kParams[k].key;  // the campaign determines every term
      ++tested;
      if (!t.dropped) {
        ++kept;
        EXPECT_GE(t.z * t.z, kTermTestChi2);
        continue;
      }
      EXPECT_LT(t.z * t.z, kTermTestChi2) << kParams[k].key;
      EXPECT_FALSE(f.id.is_determined[k]);
      EXPECT_EQ(f.blocks.Block(kParams[k].block)[kParams[k].index], 0.0);  // held at 0
    }
  }
  EXPECT_EQ(tested, 30 * 7);
  EXPECT_LE(kept, 7);
}

// With the optional terms gone, the core sigmas are the Cramer-Rao bound of
// the true model (plan check's `sigma`, for a spec without optional terms)
// within 15%, and the scatter of the estimates matches them. The same plan
// fitted with every term is far less efficient for eps_K.
TEST(TermSelection, CoreSigmasSitOnTheBoundOfTheTrueModel) {
  const Spec truth = CoreOnlyTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  const PlanCheck crb = CheckPlan(plan, truth, ObservationOptions{});
  std::array<double, kNumCoreParams> z2{}, ratio{};
  const int seeds = 30;
  for (int seed = 1; seed <= seeds; ++seed) {
    const FitResult f = SimulateAndSelect(truth, plan, 7100 + seed, nominal);
    ASSERT_TRUE(f.converged);
    for (int k = 0; k < kNumCoreParams; ++k) {
      const double err = f.blocks.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model -
                         truth.parameters[k].value;
      z2[k] += std::pow(err / *f.sigma[k], 2) / seeds;
      ratio[k] += *f.sigma[k] / *crb.sigma[k] / seeds;
    }
  }
  for (int k = 0; k < kNumCoreParams; ++k) {
    EXPECT_NEAR(ratio[k], 1.0, 0.15) << kParams[k].key;
    // rms of z over 30 seeds: within about 3 of its standard errors (0.13),
    // allowing for the few seeds where a spurious term is kept.
    EXPECT_NEAR(std::sqrt(z2[k]), 1.0, 0.4) << kParams[k].key;
  }
  EXPECT_GT(*crb.sigma_all_terms[0], 1.2 * *crb.sigma[0]);  // what estimating every term costs eps_K
}

// The lab's thermal plan with rates at two magnitudes: fitting every term
// makes eps_K's sigma 6.8 times its bound (P2, P3 and the asymmetry are
// nearly combinations of eps_K there). With the selection, a gyro without
// them gets eps_K on the bound.
TEST(TermSelection, ThermalPlanGivesEpsKItsBound) {
  Spec truth = CoreOnlyTruth();
  // The plan cannot determine the misalignment, so the fit holds it at 0: a
  // gyro without any (its cos loss would otherwise sit in eps_K).
  truth.Param("theta_x_mrad").value = truth.Param("theta_y_mrad").value = 0;
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_rates.yaml");
  const PlanCheck crb = CheckPlan(plan, truth, ObservationOptions{});
  const int k = ParamIndex("eps_K_ppm");
  EXPECT_GT(*crb.sigma_all_terms[k], 6 * *crb.sigma[k]);
  double z2 = 0;
  int at_bound = 0;
  const int seeds = 8;
  for (int seed = 1; seed <= seeds; ++seed) {
    const FitResult f = SimulateAndSelect(truth, plan, 7400 + seed, nominal);
    ASSERT_TRUE(f.converged);
    at_bound += std::abs(*f.sigma[k] / *crb.sigma[k] - 1.0) < 0.15;
    z2 += std::pow((f.blocks.sf[kEpsK0_ppm] - truth.parameters[k].value) / *f.sigma[k], 2) / seeds;
  }
  EXPECT_GE(at_bound, seeds - 1);  // a seed may keep a spurious term (1% per term)
  EXPECT_LT(std::sqrt(z2), 1.6);
}

// A gyro with the optional terms of all_terms_fog (asymmetry 150 ppm,
// temperature terms): those the campaign shows at more than 5 sigma are kept
// in every seed.
TEST(TermSelection, TermsTheGyroHasAreKept) {
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  const PlanCheck crb = CheckPlan(plan, truth, ObservationOptions{});
  int strong = 0;
  for (int k = kNumCoreParams; k < kNumParams; ++k)
    strong += std::abs(truth.parameters[k].value) > 5 * *crb.sigma_all_terms[k];
  ASSERT_GE(strong, 3);  // asymmetry and the leading temperature terms at least
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const FitResult f = SimulateAndSelect(truth, plan, 7200 + seed, nominal);
    ASSERT_TRUE(f.converged);
    for (int k = kNumCoreParams; k < kNumParams; ++k) {
      if (std::abs(truth.parameters[k].value) > 5 * *crb.sigma_all_terms[k]) {
        EXPECT_FALSE(f.tests[k].dropped) << kParams[k].key << " seed " << seed;
      }
    }
  }
}

// The same gyro: every kept term's sigma sits on the bound of the true model
// (all its terms) within 15%.
TEST(TermSelection, SigmasOfAGyroWithOptionalTermsSitOnItsBound) {
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  const PlanCheck crb = CheckPlan(plan, truth, ObservationOptions{});
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const FitResult f = SimulateAndSelect(truth, plan, 7250 + seed, nominal);
    ASSERT_TRUE(f.converged);
    for (int k = 0; k < kNumParams; ++k) {
      if (!f.sigma[k] || f.tests[k].dropped) continue;
      // A dropped weak term shrinks the others' sigmas below the all-terms
      // bound; they may not exceed it.
      EXPECT_LT(*f.sigma[k] / *crb.sigma[k], 1.15) << kParams[k].key << " seed " << seed;
      EXPECT_GT(*f.sigma[k] / *crb.sigma[k], 0.5) << kParams[k].key << " seed " << seed;
    }
  }
}

TEST(TermSelection, FixedTermsAreHeldAndFreeOnesKept) {
  const Spec truth = CoreOnlyTruth();
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  FitOptions options;
  ApplyFixSetting("eps_K_nl2_ppm=12.5", "test", &options.terms);
  ApplyFixSetting("theta_x_mrad", "test", &options.terms);  // at the nominal: 0
  ApplyFreeSetting("eps_K_asym_ppm", "test", &options.terms);
  const FitResult f = SimulateAndSelect(truth, plan, 7301, nominal, options);
  ASSERT_TRUE(f.converged);
  const int nl2 = ParamIndex("eps_K_nl2_ppm"), tx = ParamIndex("theta_x_mrad"), asym = ParamIndex("eps_K_asym_ppm");
  EXPECT_TRUE(f.fixed[nl2] && f.fixed[tx]);
  EXPECT_FALSE(f.sigma[nl2] || f.sigma[tx]);
  EXPECT_EQ(f.blocks.sf[kEpsKNl2_ppm], 12.5);
  EXPECT_EQ(f.blocks.mis[kThetaX_rad], 0.0);
  EXPECT_TRUE(f.sigma[asym]);  // free: estimated though the gyro has none
  EXPECT_FALSE(f.tests[asym].tested);
  // Names are checked.
  EXPECT_THROW(ApplyFixSetting("eps_K_nl4_ppm", "--fix", &options.terms), Error);
  EXPECT_THROW(ApplyFixSetting("eps_K_nl2_ppm=abc", "--fix", &options.terms), Error);
  EXPECT_THROW(ApplyFreeSetting("eps_K_nl2_ppm", "--free", &options.terms), Error);  // already fixed
}

}  // namespace
}  // namespace gyrocal
