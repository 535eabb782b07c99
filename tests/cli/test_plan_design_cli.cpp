// gyrocal plan design from the command line: the FOG example of
// docs/plan-design.md against the shipped acceptance campaign, the report's
// sigmas against plan check's of the written plan, and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "calib/accept.h"
#include "calib/triad.h"
#include "estimators/fit.h"
#include "estimators/plan_design.h"
#include "gyrocal_runner.h"
#include "io/calibration_io.h"
#include "io/equipment_io.h"
#include "io/limits_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kNominal = kSource + "/data/specs/fog_acceptance_nominal.yaml";
const std::string kLimits = kSource + "/testplans/limits_fog_acceptance.yaml";
const std::string kEquipment = kSource + "/data/equipment/rate_table.yaml";
const std::string kShipped = kSource + "/testplans/acceptance_campaign.yaml";

std::string Hours(double h) {
  char t[40];
  std::snprintf(t, sizeof t, "%.17g", h);
  return t;
}

nlohmann::json Design(const TempDir& dir, double budget_h, const std::string& out, const std::string& more = "") {
  const testing::Result r = Gyrocal("plan design --spec " + kNominal + " --limits " + kLimits + " --equipment " +
                                        kEquipment + " --budget-h " + Hours(budget_h) + " --format json --out " +
                                        dir.File(out) + more,
                                    dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

int DecidedIn(const nlohmann::json& j) {
  int n = 0;
  for (const auto& l : j["limits"]) n += l["decided"].get<bool>();
  return n;
}

// The shipped campaign leaves B undetermined: 3 of 4 limits decided. At the
// campaign's own time the design decides at least as many; at its needs_h,
// all four, B included.
TEST(PlanDesignCli, FogExampleBeatsTheShippedCampaignAndDecidesAllAtItsNeeds) {
  TempDir dir;
  const Spec nominal = ReadSpec(kNominal);
  const Limits limits = ReadLimits(kLimits);
  const Plan shipped = ReadPlan(kShipped);
  const LimitsAtPlan at_shipped = JudgeAtPlan(CheckPlan(shipped, nominal, {}), nominal, limits);
  EXPECT_EQ(at_shipped.Decided(), 3);
  EXPECT_FALSE(at_shipped.limits[3].sigma) << "B undetermined by a 30 min drift station";
  const double shipped_h = PlanTime_s(shipped, ReadLabEquipment(kEquipment)) / 3600;

  const nlohmann::json same_time = Design(dir, shipped_h, "same.yaml");
  EXPECT_LE(same_time["total_h"].get<double>(), shipped_h + 1e-9);
  EXPECT_GE(DecidedIn(same_time), at_shipped.Decided());
  ASSERT_TRUE(same_time["needs_all_h"].is_number());
  const double needs_all_h = same_time["needs_all_h"];
  EXPECT_GT(needs_all_h, shipped_h) << "B needs a longer drift station than the campaign has";
  double largest = 0;
  for (const auto& l : same_time["limits"]) {
    ASSERT_TRUE(l["needs_h"].is_number()) << l["name"];
    largest = std::max(largest, l["needs_h"].get<double>());
  }
  EXPECT_EQ(largest, needs_all_h);

  const nlohmann::json at_needs = Design(dir, needs_all_h, "needs.yaml");
  EXPECT_EQ(DecidedIn(at_needs), 4) << at_needs.dump(1);

  // plan check of the written plan predicts the report's sigmas: the
  // combined ones where a term the plan cannot see is held (the
  // misalignment), as a fit would hold it.
  const testing::Result check =
      Gyrocal("plan check --format json --spec " + kNominal + " --plan " + dir.File("needs.yaml"), dir);
  ASSERT_EQ(check.code, 0) << check.err;
  const nlohmann::json c = nlohmann::json::parse(check.out);
  for (const auto& l : at_needs["limits"]) {
    const std::string key = l["name"];
    const bool combined = c.contains("equipment") && c["equipment"].contains(key);
    const double sigma = combined                         ? c["equipment"][key]["combined"]
                         : c["parameters"].contains(key) ? c["parameters"][key]["sigma"]
                                                         : c["noise"][key]["sigma"];
    EXPECT_NEAR(l["sigma"].get<double>(), sigma, 1e-12 * sigma) << key;
  }
}

// With --base, the stations are the base's, only their durations chosen;
// the report gives the base's ratios beside the design's.
TEST(PlanDesignCli, BaseKeepsItsStations) {
  TempDir dir;
  const Plan shipped = ReadPlan(kShipped);
  const nlohmann::json j = Design(dir, 1.6, "based.yaml", " --base " + kShipped);
  const Plan designed = ReadPlan(dir.File("based.yaml"));
  ASSERT_EQ(designed.stations.size(), shipped.stations.size());
  for (size_t i = 0; i < designed.stations.size(); ++i) {
    EXPECT_EQ(designed.stations[i].id, shipped.stations[i].id);
    EXPECT_EQ(designed.stations[i].table_rate_deg_s, shipped.stations[i].table_rate_deg_s);
    EXPECT_EQ(designed.stations[i].temp_C, shipped.stations[i].temp_C);
  }
  EXPECT_LE(j["total_h"].get<double>(), 1.6 + 1e-9);
  for (const auto& l : j["limits"]) EXPECT_TRUE(l.contains("base_ratio")) << l["name"];
  // N is the worst of the determined ratios in the base; the design gives the drift station more.
  EXPECT_LT(j["limits"][2]["ratio"].get<double>(), j["limits"][2]["base_ratio"].get<double>());
}

// A base plan whose dwells are off the minute (20 s each, 30 min of drift):
// the search's bisections keep each block the step left alone as it is.
// Rounding them to the minute dropped the 20 s blocks, so B's needs_h came
// from a plan without the rate stations (7.31 h, under the 9.13 h that
// decided every limit); now needs_all_h is the largest needs_h, and
// nothing is shorter than the base's first plan.
TEST(PlanDesignCli, ABasePlansDwellsOffTheMinuteAreKept) {
  TempDir dir;
  std::string text = testing::ReadText(kShipped);
  text = std::regex_replace(text, std::regex("duration_s: (60|120)\\}"), "duration_s: 25}");
  const std::string base = dir.File("base.yaml");
  std::ofstream(base) << text;
  const nlohmann::json j = Design(dir, 1, "based.yaml", " --base " + base);
  const double first_h = j["limits"][0]["needs_h"];
  double largest = 0;
  for (const auto& l : j["limits"]) {
    ASSERT_TRUE(l["needs_h"].is_number()) << l["name"];
    EXPECT_GE(l["needs_h"].get<double>(), first_h) << l["name"];
    largest = std::max(largest, l["needs_h"].get<double>());
  }
  EXPECT_NEAR(first_h, 0.5013888889, 1e-9) << "the base's 20 s dwells, its drift station capped at 10 min";
  ASSERT_TRUE(j["needs_all_h"].is_number());
  EXPECT_EQ(j["needs_all_h"].get<double>(), largest);
}

// A limit no plan decides (a temperature term, without a chamber design) is
// named in the summary and in never_decided: "every limit decided" would
// claim what the plan cannot give.
TEST(PlanDesignCli, ALimitNoPlanDecidesIsNamedNotHidden) {
  TempDir dir;
  std::string text = testing::ReadText(kLimits);
  text = std::regex_replace(text, std::regex("(B_deg_h: +\\{max: 0.02\\}\n)"), "$1  bias_T1_deg_h_per_C: {max_abs: 0.01}\n");
  ASSERT_NE(text.find("bias_T1_deg_h_per_C"), std::string::npos);
  const std::string limits = dir.File("limits.yaml");
  std::ofstream(limits) << text;
  testing::Result r = Gyrocal("plan design --spec " + kNominal + " --limits " + limits + " --equipment " + kEquipment +
                                  " --budget-h 2 --format json --out " + dir.File("p.yaml"),
                              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["never_decided"].size(), 1u) << j.dump();
  EXPECT_EQ(j["never_decided"][0], "bias_T1_deg_h_per_C");
  r = Gyrocal("plan design --spec " + kNominal + " --limits " + limits + " --equipment " + kEquipment +
                  " --budget-h 2 --out " + dir.File("q.yaml") + " --report " + dir.File("d.md"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = testing::ReadText(dir.File("d.md"));
  EXPECT_NE(md.find("Not every limit can be decided: bias_T1_deg_h_per_C never"), std::string::npos) << md;
  EXPECT_EQ(md.find("Every limit decided"), std::string::npos) << md;
}

// Limits no station helps decide (a temperature term without a chamber
// design): a plan of no stations was written with exit 0, which every
// command then refused. Refused, each limit named with its reason, nothing
// written.
TEST(PlanDesignCli, NoPlanIsWrittenWhenNoStationHelpsAnyLimit) {
  TempDir dir;
  const std::string limits = dir.Write("t.yaml", "gyrocal_limits: 1\nlimits:\n  bias_T1_deg_h_per_C: {max_abs: 0.01}\n");
  const std::string out = dir.Write("p.yaml", "previous plan\n");
  const testing::Result r = Gyrocal("plan design --spec " + kNominal + " --limits " + limits + " --budget-h 2 --out " +
                                        out + " --report " + dir.File("d.md"),
                                    dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(limits + ": plan design: no station helps decide any of the limits, so no plan is written: "
                                "bias_T1_deg_h_per_C: no station the design may choose determines it"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(testing::ReadText(out), "previous plan\n");
  EXPECT_FALSE(std::filesystem::exists(dir.File("d.md")));
}

// The three gyros' checks plan check --format json prints for a triad.
std::vector<nlohmann::json> GyroDocuments(const std::string& out) {
  const nlohmann::json j = nlohmann::json::parse(out);
  return {j["x"], j["y"], j["z"]};
}

// A MEMS triad against the shipped MEMS limits (all.eps_K, all.bias,
// all.N, the inter-axis angles, the largest g-term): a triad's plan (each
// axis up at the table's rates, up and down still, a drift station), of the
// grade that holds a 1000 deg/h bias (industrial: tactical would refuse a
// unit the limits pass); plan check of the written plan predicts each
// gyro's row of the report; a unit simulated on it fits, and its bias
// lies within 4 predicted sigmas. A single gyro's base is refused by name.
TEST(PlanDesignCli, ATriadsDesignIsATriadsPlanThatPlanCheckAndFitTake) {
  TempDir dir;
  const std::string nominal = kSource + "/data/specs/mems_gyro_nominal.yaml";
  const std::string limits = kSource + "/testplans/limits_mems_imu.yaml";
  testing::Result r = Gyrocal("plan design --spec " + nominal + " --limits " + limits + " --equipment " + kEquipment +
                                  " --budget-h 1 --format json --out " + dir.File("p.yaml"),
                              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Plan plan = ReadPlan(dir.File("p.yaml"));
  EXPECT_EQ(plan.sensor, Sensor::kTriad);
  EXPECT_EQ(plan.grade, Grade::kIndustrial);
  EXPECT_EQ(plan.g_sensitivity, GSensitivity::kLinear);
  EXPECT_LE(j["total_h"].get<double>(), 1 + 1e-9);
  ASSERT_EQ(j["limits"].size(), 13u) << j.dump(1);  // 3 x 3 gyro rows, 3 angles, the g-term
  for (const auto& l : j["limits"]) EXPECT_TRUE(l["decided"].get<bool>()) << l.dump();

  r = Gyrocal("plan check --format json --spec " + nominal + " --plan " + dir.File("p.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> gyros = GyroDocuments(r.out);
  ASSERT_EQ(gyros.size(), 3u);
  int compared = 0;
  for (const auto& l : j["limits"]) {
    const std::string name = l["name"];
    const int axis = TriadAxisIndex(name.substr(0, 1));
    if (name.size() < 2 || name[1] != '.' || axis < 0) continue;
    const std::string key = name.substr(2);
    const nlohmann::json& c = gyros[axis];
    const double sigma = c["parameters"].contains(key) ? c["parameters"][key]["sigma"] : c["noise"][key]["sigma"];
    EXPECT_NEAR(l["sigma"].get<double>() / sigma, 1.0, 1e-6) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 9);

  const std::string truth = dir.Write(
      "truth.yaml", std::regex_replace(testing::ReadText(nominal), std::regex("bias_deg_h: 0"), "bias_deg_h: 500"));
  r = Gyrocal("simulate --spec " + truth + " --plan " + dir.File("p.yaml") + " --seed 7 --out " + dir.File("d.csv"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + dir.File("p.yaml") + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const TriadSpec fitted = ReadTriadOrGyroSpec(dir.File("s.yaml"));
  for (int i = 0; i < kTriadAxes; ++i)
    EXPECT_NEAR(fitted.axes[i].Param("bias_deg_h").value, 500, 4 * j["limits"][3 + i]["sigma"].get<double>()) << i;

  // The fitted spec as the nominal: the angles' sigmas are the plan's (the
  // root sum of squares of the two ia sigmas plan check gives the written
  // plan), not the fitted spec's own.
  r = Gyrocal("plan design --spec " + dir.File("s.yaml") + " --limits " + limits + " --equipment " + kEquipment +
                  " --budget-h 2 --format json --out " + dir.File("f.yaml"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json again = nlohmann::json::parse(r.out);
  r = Gyrocal("plan check --format json --spec " + dir.File("s.yaml") + " --plan " + dir.File("f.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<nlohmann::json> refit = GyroDocuments(r.out);
  ASSERT_EQ(refit.size(), 3u);
  const double xy_mrad = std::hypot(refit[0]["parameters"]["ia_Y_mrad"]["sigma"].get<double>(),
                                    refit[1]["parameters"]["ia_X_mrad"]["sigma"].get<double>());
  ASSERT_EQ(again["limits"][9]["name"], "inter_axis_angle_xy_deg");
  EXPECT_NEAR(again["limits"][9]["sigma"].get<double>(), xy_mrad * 180 / M_PI * 1e-3, 1e-3 * xy_mrad * 0.0573);

  // Rows that rest on several gyros alone: the angles need rate pairs about
  // two axes, which no one block gives (no plan was found before).
  const std::string angles =
      dir.Write("a.yaml", "gyrocal_limits: 1\nlimits:\n  inter_axis_angle_deg: {range: [89.7, 90.3]}\n");
  r = Gyrocal("plan design --spec " + nominal + " --limits " + angles + " --equipment " + kEquipment +
                  " --budget-h 0.5 --format json --out " + dir.File("a.yaml.plan"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json angles_design = nlohmann::json::parse(r.out);  // held: a loop over a temporary's part dangles
  for (const auto& l : angles_design["limits"]) EXPECT_TRUE(l["decided"].get<bool>()) << l.dump();

  r = Gyrocal("plan design --spec " + nominal + " --limits " + limits + " --budget-h 2 --out " + dir.File("q.yaml") +
                  " --base " + kShipped,
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the base plan is one gyro's, and the nominal and limits are a triad's"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("q.yaml")));
}

// Limits on no noise term (x.bias_deg_h alone) for a nominal with flicker
// (B 10 deg/h): the plan keeps a drift station, so that a fit without a
// nominal weighs the bins by the noise it shows; without one the bins'
// scatter gave white noise alone (a bias 2.6 deg/h off, sigma 0.3, against
// the 3.9 predicted). The plan written says in its header that its
// latitude is 0 (no equipment file). A nominal without noise is refused by
// its own name.
TEST(PlanDesignCli, ANominalsFlickerKeepsADriftStationAndTheLatitudeIsSaid) {
  TempDir dir;
  const std::string nominal = kSource + "/data/specs/mems_gyro_nominal.yaml";
  const std::string limits = dir.Write("x.yaml", "gyrocal_limits: 1\nlimits:\n  x.bias_deg_h: {max_abs: 1000}\n");
  testing::Result r = Gyrocal("plan design --spec " + nominal + " --limits " + limits +
                                  " --budget-h 0.5 --format json --out " + dir.File("p.yaml"),
                              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Plan plan = ReadPlan(dir.File("p.yaml"));
  EXPECT_TRUE(std::any_of(plan.stations.begin(), plan.stations.end(), [](const Station& st) { return st.allan; }));
  // Each axis up and down still: without them the g-terms sit in the biases
  // (one drift station X up fitted a bias of 100 with x.g_X 200 deg/h/g as
  // 302 +/- 7 deg/h, and accept passed it).
  for (const char* id : {"x-up", "x-down", "y-up", "y-down", "z-up", "z-down"})
    EXPECT_GE(plan.FindStation(id), 0) << id;
  EXPECT_NE(testing::ReadText(dir.File("p.yaml")).find("# Note: site.latitude_deg is 0"), std::string::npos);
  r = Gyrocal("simulate --spec " + nominal + " --plan " + dir.File("p.yaml") + " --seed 11 --out " + dir.File("d.csv"),
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + dir.File("p.yaml") + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Estimate& bias = ReadTriadOrGyroSpec(dir.File("s.yaml")).axes[0].Param("bias_deg_h");
  ASSERT_TRUE(bias.sigma);
  const double predicted = j["limits"][0]["sigma"];
  EXPECT_GT(*bias.sigma, 0.5 * predicted) << "the fit's sigma carries the flicker the plan check predicts";
  EXPECT_LT(std::abs(bias.value), 3 * *bias.sigma);

  const std::string silent = dir.Write("n.yaml", "gyrocal_spec: 1\nparameters: {bias_deg_h: 0}\n");
  r = Gyrocal("plan design --spec " + silent + " --limits " + limits + " --budget-h 0.5 --out " + dir.File("q.yaml"),
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(silent + ": gyro x: the spec's noise terms are all zero"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("q.yaml")));
}

// A fitted spec as the nominal bounds the noise its data did not show (B
// under 10 deg/h): designed at zero, the bias sigma was white noise's (0.3
// deg/h where B = 10 gives 3.9). Designed at the bound, with a note.
TEST(PlanDesignCli, ANoiseTermTheNominalOnlyBoundsIsDesignedAtItsBound) {
  TempDir dir;
  const std::string nominal = dir.Write(
      "n.yaml", "gyrocal_spec: 1\nparameters: {bias_deg_h: 0}\nnoise:\n  N_deg_rt_h: {value: 0.3, sigma: 0.01}\n"
                "  B_deg_h: {undetermined: true, upper_bound: 10}\n");
  const std::string limits = dir.Write("l.yaml", "gyrocal_limits: 1\nlimits:\n  bias_deg_h: {max_abs: 1000}\n");
  const testing::Result r = Gyrocal("plan design --spec " + nominal + " --limits " + limits +
                                        " --budget-h 0.5 --format json --out " + dir.File("p.yaml"),
                                    dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["limits"][0]["sigma"].get<double>(), 2.0) << j.dump(1);
  EXPECT_NE(j["notes"].dump().find("the nominal's B_deg_h is not determined (its data bound it): the plan is designed "
                                   "at its bound, 10 deg/h"),
            std::string::npos)
      << j["notes"].dump();
}

TEST(PlanDesignCli, BadInputIsRefusedAndNothingWritten) {
  TempDir dir;
  const std::string eq = dir.Write("e.yaml", "table: {max_rate_deg_s: 300}\nsite: {latitude_deg: 10, altitude: 3}\n");
  testing::Result r = Gyrocal("plan design --spec " + kNominal + " --limits " + kLimits + " --equipment " + eq +
                                  " --budget-h 2 --out " + dir.File("p.yaml"),
                              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(eq + ":2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("altitude"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("p.yaml")));
  r = Gyrocal("plan design --spec " + kNominal + " --limits " + kLimits + " --budget-h 0.01 --out " + dir.File("p.yaml"),
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("shorter than the smallest plan"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("p.yaml")));
  // An option's bad value sends the user to the subcommand's own help page.
  r = Gyrocal("plan design --spec " + kNominal + " --limits " + kLimits + " --budget-h abc --out " + dir.File("p.yaml"),
              dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("(see gyrocal plan design --help)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gyrocal
