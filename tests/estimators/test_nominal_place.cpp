// The nominal's place: a start value and the value of a term the data
// cannot determine, never a stand-in for a measured one. The optional
// terms are tested against zero, with or without a nominal.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/accept.h"
#include "calib/simulate.h"
#include "estimators/campaign.h"
#include "estimators/term_selection.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "budget_helpers.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
const char* const kTemperatureTerms[] = {"eps_K_T1_ppm_per_C", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2",
                                         "bias_Tdot_deg_h_per_C_min"};

// The lab's thermal plan (five soaks with rates, ramps up and down): it
// determines every temperature term, not the misalignment.
Plan ThermalPlan() { return ReadPlan(kSource + "/testplans/thermal_rates.yaml"); }

// all_terms_fog: real temperature terms (bias_T1 0.03 deg/h/degC, bias_T2
// -0.002 deg/h/degC^2, bias_Tdot 0.8 deg/h/(degC/min), eps_K_T1 4.5
// ppm/degC), with the white noise of a navigation-grade FOG (N 0.01
// deg/rt h), and a misalignment of 0.1 mrad per angle, which the plan
// cannot see (its cos loss, 1e-8, is far below eps_K's sigma).
Spec ThermalTruth() {
  Spec truth = ReadSpec(kSource + "/data/specs/all_terms_fog.yaml");
  truth.noise[kN_deg_rt_h].value = 0.01;
  truth.Param("theta_x_mrad").value = 0.1;
  truth.Param("theta_y_mrad").value = -0.1;
  return truth;
}

Spec FitWithNominal(const Spec& truth, const Spec& nominal, const Plan& plan, uint64_t seed) {
  SimulateOptions sim;
  sim.seed = seed;
  std::vector<Observations> runs;
  runs.push_back(SimulateObservations(truth, plan, sim, ObservationOptions{}));
  CampaignInputs in;
  in.plan = &plan;
  in.nominal = &nominal;
  const CampaignFit fit = FitCampaign(in, std::move(runs));
  EXPECT_TRUE(fit.converged) << fit.solver_report;
  return fit.spec;
}

// The truth itself as the nominal: each temperature term is measured (value
// and sigma, within 3 sigma of the truth), neither held nor tested against
// the nominal. (Tested against the nominal, each came out near z = 0 and
// was replaced by the nominal's value.)
TEST(NominalPlace, ThermalRunWithTheTruthAsNominalMeasuresEveryTemperatureTerm) {
  const Plan plan = ThermalPlan();
  const Spec truth = ThermalTruth();
  const Spec spec = FitWithNominal(truth, truth, plan, 3801);
  const std::string yaml = SpecToText(spec, SpecFormat::kYaml);
  for (const char* key : kTemperatureTerms) {
    const Estimate& e = spec.Param(key);
    ASSERT_TRUE(e.sigma) << key;
    EXPECT_FALSE(e.not_significant || e.undetermined) << key;
    EXPECT_TRUE(e.held_from.empty()) << key;
    EXPECT_NEAR(e.value, truth.Param(key).value, 3 * *e.sigma) << key;
    // Far from zero by the data's own sigma, so the test against zero keeps
    // it (the combined sigma adds the shares of the terms held at the
    // nominal without a sigma: the misalignment, the nonlinearity).
    EXPECT_GT(std::abs(e.value / testing::TypeASigma(spec, key)), 10.0) << key;
    const size_t at = yaml.find(std::string(key) + ":");
    ASSERT_NE(at, std::string::npos) << key;
    const std::string entry = yaml.substr(at, yaml.find('\n', yaml.find("sigma:", at)) - at);
    EXPECT_EQ(entry.find("held_at"), std::string::npos) << entry;
  }
}

// A term the gyro lacks that the nominal gives: reported not shown against
// zero, held at 0, its test's value within its noise of 0; never kept as
// "far from the nominal", nor replaced by the nominal's value.
TEST(NominalPlace, ATermTheGyroLacksIsNotShownAgainstZeroWhateverTheNominalSays) {
  const Plan plan = ThermalPlan();
  Spec truth = ThermalTruth();
  truth.Param("bias_T2_deg_h_per_C2").value = 0;
  Spec nominal = truth;
  nominal.Param("bias_T2_deg_h_per_C2").value = -0.002;  // the datasheet's
  const Spec spec = FitWithNominal(truth, nominal, plan, 3802);
  const Estimate& e = spec.Param("bias_T2_deg_h_per_C2");
  ASSERT_TRUE(e.not_significant) << SpecToText(spec, SpecFormat::kYaml);
  EXPECT_EQ(e.value, 0.0);  // held at 0, the model the test accepted
  EXPECT_GT(e.tested_sigma, 0.0);
  EXPECT_LT(std::pow(e.tested_value / e.tested_sigma, 2), kTermTestChi2);
  EXPECT_DOUBLE_EQ(e.bound_95, Bound95(e.tested_value, e.tested_sigma));
  EXPECT_LT(e.bound_95, 0.002 / 5);  // the data exclude the nominal's value
  // The terms the gyro has are still measured.
  EXPECT_TRUE(spec.Param("bias_T1_deg_h_per_C").sigma && !spec.Param("bias_T1_deg_h_per_C").not_significant);
}

// The misalignment the plan cannot determine is held at the nominal's value
// and says so (held_at, held_from: nominal), through the file and back; a
// limit on it is INCONCLUSIVE, "held at the nominal, not measured" (FAIL
// under guarded acceptance), even where the held value lies inside it.
TEST(NominalPlace, AnUndeterminedTermHeldAtTheNominalIsNotMeasured) {
  const Plan plan = ThermalPlan();
  const Spec truth = ThermalTruth();
  const Spec spec = FitWithNominal(truth, truth, plan, 3803);
  const Estimate& tx = spec.Param("theta_x_mrad");
  ASSERT_TRUE(tx.undetermined);
  EXPECT_EQ(tx.value, 0.1);
  EXPECT_EQ(tx.held_from, "nominal");
  const std::string yaml = SpecToText(spec, SpecFormat::kYaml);
  EXPECT_NE(yaml.find("theta_x_mrad:\n    undetermined: true\n    held_at: 0.1\n    held_from: nominal"),
            std::string::npos)
      << yaml;
  for (SpecFormat format : {SpecFormat::kYaml, SpecFormat::kJson}) {
    testing::TempDir dir;
    const std::string path = dir.File(format == SpecFormat::kYaml ? "s.yaml" : "s.json");
    WriteSpec(spec, path, format);
    const Spec back = ReadSpec(path);
    EXPECT_TRUE(back.Param("theta_x_mrad").undetermined);
    EXPECT_EQ(back.Param("theta_x_mrad").held_from, "nominal");
    EXPECT_EQ(back.Param("theta_x_mrad").value, 0.1);
  }
  Limits limits;
  limits.limits.push_back({"theta_x_mrad", "|x| <= 1", -1, 1, 3});
  limits.limits.push_back({"bias_deg_h", "|x| <= 100", -100, 100, 4});
  limits.on_warning = OnWarning::kReport;  // this row's verdict, not the warnings'
  Acceptance a = Judge(spec, limits);
  ASSERT_EQ(a.results.size(), 2u);
  EXPECT_EQ(a.results[0].verdict, Verdict::kInconclusive);
  EXPECT_FALSE(a.results[0].determined);
  EXPECT_NE(a.results[0].basis.find("held at the nominal, not measured"), std::string::npos) << a.results[0].basis;
  EXPECT_EQ(a.results[1].verdict, Verdict::kPass);
  EXPECT_EQ(a.overall, Verdict::kInconclusive);
  limits.rule = DecisionRule::kGuardedAcceptance;
  EXPECT_EQ(Judge(spec, limits).results[0].verdict, Verdict::kFail);
  // Held at 0 without a nominal: no held_from, judged as before.
  Spec plain = spec;
  plain.Param("theta_x_mrad").held_from.clear();
  limits.rule = DecisionRule::kThreeWay;
  EXPECT_EQ(Judge(plain, limits).results[0].basis, "not determined by the tests");
}

// The misalignment the plan cannot see, held at 0 while the gyro has 0.1
// mrad, and a nominal that gives its sigma (0.1 mrad, the fixture's
// tolerance). The same noise fitted with and without the true misalignment
// isolates its effect: eps_K moves by the cos loss, 1e6 (1/cos 0.1 mrad - 1)
// = 0.005 ppm (up: the output is lower), which is the budget's share of each
// angle at +/-u; the bias
// moves by its share of theta_x. Both shares are in the sigmas, and the note
// says what was held and how much it moves each figure.
TEST(NominalPlace, AHeldMisalignmentIsInTheSigmasOfWhatItMoves) {
  const Plan plan = ThermalPlan();
  Spec truth = ThermalTruth();
  truth.Param("theta_x_mrad").value = 0.1;
  truth.Param("theta_y_mrad").value = 0.0;
  Spec aligned = truth;
  aligned.Param("theta_x_mrad").value = 0.0;
  Spec nominal = truth;
  for (const char* key : {"theta_x_mrad", "theta_y_mrad"}) {
    nominal.Param(key).value = 0.0;
    nominal.Param(key).sigma = 0.1;
  }
  const Spec spec = FitWithNominal(truth, nominal, plan, 3804);
  const Spec reference = FitWithNominal(aligned, nominal, plan, 3804);
  ASSERT_TRUE(spec.Param("theta_x_mrad").undetermined);
  const auto budget = testing::UncertaintyBudget(spec);
  ASSERT_FALSE(budget.is_null());
  const double cos_loss_ppm = 1e6 * (1 / std::cos(1e-4) - 1);
  const double eps_moved_ppm = spec.Param("eps_K_ppm").value - reference.Param("eps_K_ppm").value;
  EXPECT_NEAR(eps_moved_ppm, cos_loss_ppm, 0.1 * cos_loss_ppm);
  EXPECT_NEAR(budget["eps_K_ppm"]["held: theta_x_mrad"].get<double>(), cos_loss_ppm, 0.1 * cos_loss_ppm);
  EXPECT_NEAR(budget["eps_K_ppm"]["held: theta_y_mrad"].get<double>(), cos_loss_ppm, 0.1 * cos_loss_ppm);
  const double bias_moved = spec.Param("bias_deg_h").value - reference.Param("bias_deg_h").value;
  const double bias_share = budget["bias_deg_h"]["held: theta_x_mrad"].get<double>();
  EXPECT_NEAR(std::abs(bias_moved), bias_share, 0.05 * bias_share);
  // In the sigma, with the shares of the other held terms (the nominal's
  // nonlinearity, given without a sigma: its plausible range).
  EXPECT_GE(*spec.Param("bias_deg_h").sigma, std::hypot(testing::TypeASigma(spec, "bias_deg_h"), bias_share));
  std::string note;
  for (const std::string& n : spec.fit->notes)
    if (n.rfind("held terms in the sigmas", 0) == 0) note = n;
  EXPECT_NE(note.find("theta_x_mrad held at 0 mrad, not determined by the data (u 0.1 mrad) moves"),
            std::string::npos)
      << note;
  EXPECT_NE(note.find("bias_deg_h by "), std::string::npos) << note;
}

}  // namespace
}  // namespace gyrocal
