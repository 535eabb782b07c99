// Faults in a lab's data, end to end through `gyrocal fit`: a burst of
// spikes in the drift station or in one rate station, a span excluded, a
// station left out, a gap. Each is named with its station, recorded in the
// spec, and, when clipped or excluded, the result comes back to the clean
// one. Then what the customer reads of such a fit: the warnings on the
// sheet, and the test equipment's share of every sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "calib/spec.h"
#include "cli/gyrocal_runner.h"
#include "io/spec_io.h"
#include "budget_helpers.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::Result;
using testing::TempDir;

// A 100 Hz FOG on a rate table and a 5 min drift station (allan: true).
constexpr char kPlan[] =
    "gyrocal_plan: 1\nname: fog faults\nsite: {latitude_deg: 48.1}\nsample_rate_hz: 100\nT_ref_C: 25\n"
    "settle_s: 2\nstations:\n"
    "  - {id: sf+10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 10,   duration_s: 20}\n"
    "  - {id: sf-10,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -10,  duration_s: 20}\n"
    "  - {id: sf+50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: 50,   duration_s: 20}\n"
    "  - {id: sf-50,  mount: {IRA: up, IRX: east}, table_rate_deg_s: -50,  duration_s: 20}\n"
    "  - {id: sf+300, mount: {IRA: up, IRX: east}, table_rate_deg_s: 300,  duration_s: 20}\n"
    "  - {id: sf-300, mount: {IRA: up, IRX: east}, table_rate_deg_s: -300, duration_s: 20}\n"
    "  - {id: drift,  mount: {IRA: up, IRX: east}, duration_s: 300, allan: true}\n";
constexpr char kSpec[] =
    "gyrocal_spec: 1\ngyro: {model: FOG, serial: f1}\nT_ref_C: 25\nparameters:\n"
    "  eps_K_ppm: {value: -350}\n  bias_deg_h: {value: 0.8}\nnoise:\n  N_deg_rt_h: {value: 0.003}\n";
constexpr double kN = 0.003;

struct Campaign {
  TempDir dir;
  std::string plan, clean;
  Campaign() {
    plan = dir.Write("plan.yaml", kPlan);
    const std::string spec = dir.Write("spec.yaml", kSpec);
    clean = dir.File("clean.csv");
    const Result r = Gyrocal("simulate --spec " + spec + " --plan " + plan + " --out " + clean + " --seed 4", dir);
    EXPECT_EQ(r.code, 0) << r.err;
  }
  // The clean data with each row of `station` at t (s from its start) passed
  // through edit (which may return "" to drop the row).
  std::string Edited(const std::string& name, const std::string& station,
                     const std::function<std::string(double t, const std::string& row)>& edit) const {
    std::istringstream in(testing::ReadText(clean));
    std::string out, line;
    double start = -1;
    while (std::getline(in, line)) {
      const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1);
      if (line[0] == '#' || line.rfind("time_s", 0) == 0 || line.substr(c1 + 1, c2 - c1 - 1) != station) {
        out += line + "\n";
        continue;
      }
      const double t = std::stod(line.substr(0, c1));
      if (start < 0) start = t;
      const std::string edited = edit(t - start, line);
      if (!edited.empty()) out += edited + "\n";
    }
    return dir.Write(name, out);
  }
  // Ten spikes of 1.5e4 to 2e4 deg/h, one-sided (a DAQ glitch), every fifth
  // sample from t0 (0.5 s).
  std::string Burst(const std::string& name, const std::string& station, double t0_s) const {
    return Edited(name, station, [t0_s](double t, const std::string& row) {
      const long k = std::lround((t - t0_s) * 100);
      if (k < 0 || k >= 50 || k % 5 != 0) return row;
      const size_t c2 = row.find(',', row.find(',') + 1), c3 = row.find(',', c2 + 1);
      const double y = std::stod(row.substr(c2 + 1, c3 - c2 - 1)) + (k % 10 ? 1.5e4 : 2e4);
      char text[64];
      std::snprintf(text, sizeof text, "%.17g", y);
      return row.substr(0, c2 + 1) + text + row.substr(c3);
    });
  }
  Spec Fit(const std::string& data, const std::string& extra, Result* r) const {
    const std::string out = dir.File("fit.yaml");
    std::filesystem::remove(out);
    *r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + out + extra, dir);
    EXPECT_EQ(r->code, 0) << r->err;
    return r->code == 0 ? ReadSpec(out) : Spec{};
  }
};

const StationFitRow* Row(const Spec& spec, const std::string& id) {
  for (const StationFitRow& s : spec.fit->per_run.front().stations)
    if (s.id == id) return &s;
  return nullptr;
}

bool NotesHave(const Spec& spec, const std::string& text) {
  for (const std::string& n : spec.fit->notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

double Param(const Spec& spec, const char* key) { return spec.parameters[ParamIndex(key)].value; }
double Sigma(const Spec& spec, const char* key) { return spec.parameters[ParamIndex(key)].sigma.value_or(0); }

// A burst in the drift station multiplies N: the fit says so, naming the
// station, its count and first times, in stderr, the station's row and the
// notes. Clipped, N comes back within 3 sigma of the truth, and the
// provenance records the clip.
TEST(CliFaults, ABurstInTheDriftStationIsNamedAndClippedOnRequest) {
  Campaign c;
  const std::string data = c.Burst("burst.csv", "drift", 100);
  Result r;
  const Spec raw = c.Fit(data, "", &r);
  EXPECT_NE(r.err.find("warning: station drift: 10 samples beyond 10 robust sigmas"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the first at t = 100, 100.05, 100.1"), std::string::npos) << r.err;
  ASSERT_TRUE(raw.fit && Row(raw, "drift"));
  EXPECT_EQ(Row(raw, "drift")->faults.outliers, 10);
  EXPECT_EQ(Row(raw, "drift")->faults.clipped, 0);
  EXPECT_EQ(Row(raw, "sf+10")->faults.outliers, 0);
  EXPECT_TRUE(NotesHave(raw, "WARNING: station drift: 10 samples"));
  // The spec's top-level warnings list carries it, for whoever accepts it.
  ASSERT_FALSE(raw.warnings.empty());
  EXPECT_EQ(raw.warnings.front().rfind("station drift: 10 samples", 0), 0u) << raw.warnings.front();
  // Left in, the burst makes the white noise 80 times the truth or hides
  // it behind other terms; the noise terms' note says they rest on it.
  EXPECT_TRUE(raw.noise[kN_deg_rt_h].undetermined || raw.noise[kN_deg_rt_h].value > 10 * kN);
  EXPECT_NE(raw.noise[kN_deg_rt_h].note.find("10 outlier samples beyond 10 robust sigmas, not clipped: the terms rest "
                                             "on them"),
            std::string::npos);
  const Spec clipped = c.Fit(data, " --clip-outliers 8", &r);
  EXPECT_NE(r.err.find("clipped (--clip-outliers)"), std::string::npos) << r.err;
  EXPECT_EQ(Row(clipped, "drift")->faults.clipped, 10);
  ASSERT_TRUE(clipped.noise[kN_deg_rt_h].sigma);
  EXPECT_NEAR(clipped.noise[kN_deg_rt_h].value, kN, 3 * *clipped.noise[kN_deg_rt_h].sigma);
  ASSERT_EQ(clipped.provenance->data_edits.size(), 2u);
  EXPECT_EQ(clipped.provenance->data_edits[0], "outliers clipped at 8 robust sigmas of each block's robust line");
  EXPECT_EQ(clipped.provenance->data_edits[1], "station drift: 10 samples clipped");
  // The spec with its faults and edits, and a plan with fit.exclude, meet
  // their schemas.
  std::string plan = kPlan;
  plan.replace(plan.find("stations:"), 9, "fit: {exclude: [sf-50, \"drift:10-20.5\"]}\nstations:");
  const std::string validate = "/usr/bin/python3 " + std::string(GYROCAL_SOURCE_DIR) + "/tests/validate_schema.py " +
                               GYROCAL_SOURCE_DIR + "/schemas/";
  const std::string log = c.dir.File("v.txt");
  r = Gyrocal("fit --plan " + c.plan + " --data " + data + " --out " + c.dir.File("fit.json") +
                  " --format json --clip-outliers 8 --exclude sf-10:1-2",
              c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::system((validate + "gyrocal_spec_v1.schema.json " + c.dir.File("fit.json") + " > " + log + " 2>&1").c_str()),
            0) << testing::ReadText(log);
  EXPECT_EQ(std::system((validate + "gyrocal_plan_v1.schema.json " + c.dir.Write("px.yaml", plan) + " > " + log +
                         " 2>&1").c_str()),
            0) << testing::ReadText(log);
}

// A burst in one rate station: named; clipped or excluded as a span, the
// scale factor comes back within 3 sigma of the clean fit's.
TEST(CliFaults, ABurstInARateStationIsNamedClippedOrExcluded) {
  Campaign c;
  Result r;
  const Spec clean = c.Fit(c.clean, "", &r);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const std::string data = c.Burst("burst.csv", "sf-50", 10);
  const Spec raw = c.Fit(data, "", &r);
  EXPECT_NE(r.err.find("warning: station sf-50: 10 samples beyond 10 robust sigmas"), std::string::npos) << r.err;
  // Left in, the burst's misfit sits at sf-50 (the optional terms taken up
  // to fit it do not hide it): no flicker is fitted to hide it, and the
  // chi2 warning names the station, and it first among the worst.
  EXPECT_NE(r.err.find("the misfit sits at station sf-50: without it chi2/dof is"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the worst stations: sf-50 ("), std::string::npos) << r.err;
  EXPECT_EQ(raw.fit->per_run.front().noise_model.find("B ="), std::string::npos) << raw.fit->per_run.front().noise_model;
  EXPECT_NE(r.out.find("data faults (see the notes): sf-50 (10 outliers left in)"), std::string::npos) << r.out;
  const double eps = Param(clean, "eps_K_ppm"), sigma = Sigma(clean, "eps_K_ppm");
  const Spec clipped = c.Fit(data, " --clip-outliers 8", &r);
  EXPECT_NEAR(Param(clipped, "eps_K_ppm"), eps, 3 * sigma);
  const Spec excluded = c.Fit(data, " --exclude sf-50:9.5-11", &r);
  EXPECT_EQ(r.err.find("robust sigmas"), std::string::npos) << r.err;
  EXPECT_NEAR(Param(excluded, "eps_K_ppm"), eps, 3 * sigma);
  ASSERT_EQ(Row(excluded, "sf-50")->faults.excluded_s.size(), 1u);
  EXPECT_EQ(Row(excluded, "sf-50")->faults.excluded_s[0][0], 9.5);
  EXPECT_EQ(excluded.provenance->data_edits, std::vector<std::string>{"excluded: sf-50:9.5-11"});
  EXPECT_TRUE(NotesHave(excluded, "station sf-50: span(s) t = 9.5-11 s"));
}

// A whole station left out, from the command line or the plan's
// fit.exclude: it is absent from the stations, named in the notes and the
// record, and the fit stands on the rest. A station the plan lacks is an
// error, exit 2.
TEST(CliFaults, AStationIsLeftOutByCommandLineOrPlan) {
  Campaign c;
  const std::string data = c.Burst("burst.csv", "sf-50", 10);
  Result r;
  const Spec cli = c.Fit(data, " --exclude sf-50", &r);
  EXPECT_EQ(Row(cli, "sf-50"), nullptr);
  EXPECT_TRUE(NotesHave(cli, "station sf-50: excluded from the fit"));
  EXPECT_EQ(cli.provenance->data_edits, std::vector<std::string>{"excluded: sf-50"});
  std::string text = kPlan;
  text.replace(text.find("stations:"), 9, "fit: {exclude: [sf-50]}\nstations:");
  const std::string plan = c.dir.Write("plan_exclude.yaml", text);
  r = Gyrocal("fit --plan " + plan + " --data " + data + " --out " + c.dir.File("p.yaml"), c.dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadSpec(c.dir.File("p.yaml")).parameters[ParamIndex("eps_K_ppm")].value, Param(cli, "eps_K_ppm"));
  r = Gyrocal("fit --plan " + c.plan + " --data " + data + " --out " + c.dir.File("x.yaml") + " --exclude sf-77", c.dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("has no station 'sf-77'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(c.dir.File("x.yaml")));
}

// A 0.5 s gap inside a station (a cable moved) is not refused: it is named,
// and the bins use the samples either side.
TEST(CliFaults, AGapInAStationIsNamedNotRefused) {
  Campaign c;
  const std::string data =
      c.Edited("gap.csv", "sf+300", [](double t, const std::string& row) { return t >= 8 && t < 8.5 ? "" : row; });
  Result r;
  const Spec spec = c.Fit(data, "", &r);
  EXPECT_NE(r.err.find("station sf+300: gap(s) in the data at t = 7.99-8.5 s"), std::string::npos) << r.err;
  ASSERT_EQ(Row(spec, "sf+300")->faults.gaps_s.size(), 1u);
}

// A robust loss keeps one station's fault in that station: ten rate
// stations, a burst in one, --loss huber. That station alone is
// down-weighted (its bins' weights come from their own residuals, before the
// whitening that would mix them), and eps_K comes within 3 sigma of the
// clean fit.
TEST(CliFaults, ARobustLossDownWeightsTheGlitchedStationAlone) {
  Campaign c;
  std::string text = kPlan;
  text.replace(text.find("  - {id: sf+10,"), 0,
               "  - {id: sf+1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: 1,    duration_s: 20}\n"
               "  - {id: sf-1,   mount: {IRA: up, IRX: east}, table_rate_deg_s: -1,   duration_s: 20}\n"
               "  - {id: sf+100, mount: {IRA: up, IRX: east}, table_rate_deg_s: 100,  duration_s: 20}\n"
               "  - {id: sf-100, mount: {IRA: up, IRX: east}, table_rate_deg_s: -100, duration_s: 20}\n");
  text.erase(text.find("  - {id: drift,"));
  c.plan = c.dir.Write("ten.yaml", text);
  const Result sim = Gyrocal("simulate --spec " + c.dir.File("spec.yaml") + " --plan " + c.plan + " --out " + c.clean +
                                 " --seed 9", c.dir);
  ASSERT_EQ(sim.code, 0) << sim.err;
  Result r;
  const Spec clean = c.Fit(c.clean, "", &r);
  const Spec robust = c.Fit(c.Burst("burst.csv", "sf-50", 10), " --loss huber", &r);
  ASSERT_TRUE(robust.fit && robust.fit->per_run.front().downweighted_stations);
  EXPECT_EQ(*robust.fit->per_run.front().downweighted_stations, std::vector<std::string>{"sf-50"});
  EXPECT_NEAR(Param(robust, "eps_K_ppm"), Param(clean, "eps_K_ppm"), 3 * Sigma(clean, "eps_K_ppm"));
}

// A consumer MEMS gyro (bias 288 deg/h, eps_K 2%): beyond a tactical gyro's
// plausible range, so refused as a likely unit mistake with a hint naming
// the plan's grade; with `grade: consumer` it is fitted. Its data 100 times
// too large is refused with the ratio named (100 / 1.02 = 98).
TEST(CliFaults, PlausibleRangesFollowTheGrade) {
  Campaign c;
  const std::string mems = c.dir.Write(
      "mems.yaml", "gyrocal_spec: 1\ngyro: {model: MEMS, serial: m1}\nT_ref_C: 25\nparameters:\n"
                   "  eps_K_ppm: {value: 20000}\n  bias_deg_h: {value: 288}\nnoise:\n  N_deg_rt_h: {value: 0.3}\n");
  const Result sim = Gyrocal("simulate --spec " + mems + " --plan " + c.plan + " --out " + c.clean + " --seed 2", c.dir);
  ASSERT_EQ(sim.code, 0) << sim.err;
  Result r = Gyrocal("fit --plan " + c.plan + " --data " + c.clean + " --out " + c.dir.File("m.yaml"), c.dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside its plausible range for a tactical gyro"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("grade: navigation, tactical, industrial or consumer"), std::string::npos) << r.err;
  // Data 100 times too large is named as such, whatever the grade.
  std::string scaled;
  {
    std::istringstream in(testing::ReadText(c.clean));
    for (std::string line; std::getline(in, line);) {
      if (line[0] != '#' && line.rfind("time_s", 0) != 0) {
        const size_t c2 = line.find(',', line.find(',') + 1), c3 = line.find(',', c2 + 1);
        line = line.substr(0, c2 + 1) + std::to_string(100 * std::stod(line.substr(c2 + 1, c3 - c2 - 1))) + line.substr(c3);
      }
      scaled += line + "\n";
    }
  }
  r = Gyrocal("fit --plan " + c.plan + " --data " + c.dir.Write("x100.csv", scaled) + " --out " + c.dir.File("m.yaml"),
              c.dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at every rate station the output is 98.0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("in another unit (mV or counts?"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(unit)"), std::string::npos) << r.err;
  std::string text = kPlan;
  text.replace(text.find("stations:"), 9, "grade: consumer\nstations:");
  c.plan = c.dir.Write("consumer.yaml", text);
  const Spec fitted = c.Fit(c.clean, "", &r);
  EXPECT_NEAR(Param(fitted, "bias_deg_h"), 288, 3 * Sigma(fitted, "bias_deg_h"));
  EXPECT_NEAR(Param(fitted, "eps_K_ppm"), 20000, 3 * Sigma(fitted, "eps_K_ppm"));
}

// The equipment's uncertainties in every sigma. A table rate known to 10
// ppm adds 10 (1 + 1e-6 eps_K) = 9.9965 ppm to eps_K's sigma; a level known
// to 1 mrad about east turns the vertical Earth rate by 1e-3 Omega
// cos(48.1 deg) = 0.010044 deg/h, the bias's share. The sigmas are the
// combined ones, the budget is in the spec and on the sheet.
TEST(CliFaults, TheEquipmentsShareIsInEverySigma) {
  Campaign c;
  std::string text = kPlan;
  text.replace(text.find("stations:"), 9, "equipment: {table_rate_ppm: 10, tilt_mrad: 1}\nstations:");
  const std::string plan = c.dir.Write("equipment.yaml", text);
  Result r;
  const Spec plain = c.Fit(c.clean, "", &r);
  r = Gyrocal("fit --plan " + plan + " --data " + c.clean + " --out " + c.dir.File("e.yaml"), c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Spec spec = ReadSpec(c.dir.File("e.yaml"));
  std::string budget;
  for (const auto& [key, value] : spec.extra)
    if (key == "uncertainty_budget") budget = value;
  ASSERT_FALSE(budget.empty());
  const auto b = nlohmann::json::parse(budget)["parameters"];
  EXPECT_NEAR(b["eps_K_ppm"]["table_rate_ppm"].get<double>(), 10 * (1 - 350e-6), 1e-3);
  const double earth_deg_h = 7.2921150e-5 * 180 / M_PI * 3600;
  EXPECT_NEAR(b["bias_deg_h"]["tilt_mrad (about east)"].get<double>(), 1e-3 * earth_deg_h * std::cos(48.1 * M_PI / 180),
              2e-4);
  // The plan cannot see the misalignment: held at 0, its share is in both.
  EXPECT_NEAR(b["eps_K_ppm"]["type_a"].get<double>(), testing::TypeASigma(plain, "eps_K_ppm"), 1e-12);
  EXPECT_NEAR(b["eps_K_ppm"]["held: theta_x_mrad"].get<double>(),
              testing::UncertaintyBudget(plain)["eps_K_ppm"]["held: theta_x_mrad"].get<double>(), 1e-6);
  EXPECT_DOUBLE_EQ(Sigma(spec, "eps_K_ppm"), b["eps_K_ppm"]["combined"].get<double>());
  EXPECT_NEAR(Sigma(spec, "eps_K_ppm"), std::hypot(Sigma(plain, "eps_K_ppm"), 10 * (1 - 350e-6)), 1e-3);
  ASSERT_TRUE(spec.covariance);
  EXPECT_NEAR(std::sqrt(spec.covariance->matrix(0, 0)), Sigma(spec, "eps_K_ppm"), 1e-9);
  r = Gyrocal("report --spec " + c.dir.File("e.yaml") + " --out " + c.dir.File("e.html"), c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::ReadText(c.dir.File("e.html"));
  EXPECT_NE(html.find("<h2>Uncertainty budget</h2>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Test conditions</h2>"), std::string::npos);
  EXPECT_NE(html.find("<tr><th>site latitude</th><td>48.1 deg</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("-300, -50, -10, 0, 10, 50, 300 deg/s"), std::string::npos);
  EXPECT_NE(html.find("input per output; the output is 350"), std::string::npos);
  // Plan check predicts the same budget from the plan alone (the gyro's true
  // values and noise as the spec), and what the drift station gives of N:
  // as a fit with that spec as its nominal (whose noise model it then is)
  // finds them.
  r = Gyrocal("fit --plan " + plan + " --data " + c.clean + " --nominal " + c.dir.File("spec.yaml") + " --out " +
                  c.dir.File("n.yaml"),
              c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Spec with_nominal = ReadSpec(c.dir.File("n.yaml"));
  r = Gyrocal("plan check --plan " + plan + " --spec " + c.dir.File("spec.yaml") + " --format json", c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto check = nlohmann::json::parse(r.out);
  const auto& eps = check["equipment"]["eps_K_ppm"];
  EXPECT_NEAR(eps["table_rate_ppm"].get<double>(), 10 * (1 - 350e-6), 1e-3);
  EXPECT_NEAR(check["equipment"]["bias_deg_h"]["tilt_mrad (about east)"].get<double>(),
              1e-3 * earth_deg_h * std::cos(48.1 * M_PI / 180), 2e-4);
  for (const char* key : {"eps_K_ppm", "bias_deg_h"})
    EXPECT_NEAR(check["equipment"][key]["combined"].get<double>(), Sigma(with_nominal, key),
                0.1 * Sigma(with_nominal, key))
        << key;
  const double n_sigma = check["noise"]["N_deg_rt_h"]["sigma"].get<double>();
  ASSERT_TRUE(spec.noise[kN_deg_rt_h].sigma);
  EXPECT_NEAR(n_sigma, *spec.noise[kN_deg_rt_h].sigma, 0.2 * n_sigma);
  EXPECT_EQ(check["noise"]["station"], "drift");
  EXPECT_TRUE(check["noise"]["B_deg_h"]["undetermined"].get<bool>());
  r = Gyrocal("plan check --plan " + plan + " --spec " + c.dir.File("spec.yaml"), c.dir);
  EXPECT_NE(r.out.find("+ equipment"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("noise: N_deg_rt_h = 0.003"), std::string::npos) << r.out;
}

// A plan at one temperature does not test the temperature terms: with a
// chamber drifting 0.1 degC the fit could bound them, but that is no test,
// so the spec and the sheet say "not tested", with no value and no bound.
TEST(CliFaults, TemperatureTermsOfAOneTemperaturePlanAreNotTested) {
  Campaign c;
  std::istringstream in(testing::ReadText(c.clean));
  std::string data;
  int row = 0;
  for (std::string line; std::getline(in, line);) {
    if (line[0] != '#' && line.rfind("time_s", 0) != 0)
      line = line.substr(0, line.rfind(',') + 1) + std::to_string(25 + 0.05 * std::sin(++row / 20000.0));
    data += line + "\n";
  }
  Result r;
  const Spec spec = c.Fit(c.dir.Write("drifting.csv", data), "", &r);
  for (const char* key : {"bias_T1_deg_h_per_C", "eps_K_T1_ppm_per_C", "bias_Tdot_deg_h_per_C_min"}) {
    const Estimate& e = spec.Param(key);
    EXPECT_TRUE(e.undetermined) << key;
    EXPECT_FALSE(e.upper_bound) << key;
    EXPECT_EQ(e.note.rfind("not tested: the plan holds one temperature", 0), 0u) << key << ": " << e.note;
  }
  r = Gyrocal("report --spec " + c.dir.File("fit.yaml") + " --out " + c.dir.File("t.html"), c.dir);
  EXPECT_NE(testing::ReadText(c.dir.File("t.html")).find("not tested: the plan holds one temperature"),
            std::string::npos);
}

// plan check makes the fit's decisions: on a rate-table plan (IRA up only)
// the misalignment is undetermined for both, and the sigmas agree within
// 10% with the fit's of a simulated run.
TEST(CliFaults, PlanCheckAgreesWithTheFit) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  const std::string plan = source + "/testplans/rate_table_scale_factor.yaml";
  const std::string spec = source + "/data/specs/table1_fog.yaml";
  const Result check = Gyrocal("plan check --plan " + plan + " --spec " + spec + " --format json", dir);
  ASSERT_EQ(check.code, 0) << check.err;
  const auto j = nlohmann::json::parse(check.out)["parameters"];
  EXPECT_TRUE(j["theta_x_mrad"].value("undetermined", false)) << j["theta_x_mrad"];
  EXPECT_TRUE(j["theta_y_mrad"].value("undetermined", false)) << j["theta_y_mrad"];
  ASSERT_EQ(Gyrocal("simulate --spec " + spec + " --plan " + plan + " --out " + dir.File("d.csv") + " --seed 5", dir).code,
            0);
  const Result fit = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --nominal " + spec + " --out " +
                                 dir.File("f.yaml"),
                             dir);
  ASSERT_EQ(fit.code, 0) << fit.err;
  const Spec fitted = ReadSpec(dir.File("f.yaml"));
  EXPECT_TRUE(fitted.Param("theta_x_mrad").undetermined);
  // The type A sigmas, and the combined ones with the shares of the held
  // misalignment (plan check moves it as the fit does).
  const auto combined = nlohmann::json::parse(check.out)["equipment"];
  for (const char* key : {"eps_K_ppm", "bias_deg_h"}) {
    EXPECT_NEAR(j[key]["sigma"].get<double>() / testing::TypeASigma(fitted, key), 1.0, 0.10) << key;
    EXPECT_NEAR(combined[key]["combined"].get<double>() / Sigma(fitted, key), 1.0, 0.10) << key;
  }
}

// plan check says what the Allan station can show of the noise: with N
// 0.003 deg/sqrt(h) and B 0.01 deg/h the flicker floor (0.664 B)^2 passes
// the white line (60 N)^2 / tau at 736 s, first past it on the octave grid
// at 1311 s; the 5 min station at 100 Hz reaches 81.9 s (the analysis' last
// octave, not half the station's 298 s).
TEST(CliFaults, PlanCheckSaysWhetherTheNoiseTermsCanBeReached) {
  Campaign c;
  const std::string spec = c.dir.Write(
      "b.yaml", std::string(kSpec) + "  B_deg_h: {value: 0.01}\n");
  const Result r = Gyrocal("plan check --plan " + c.plan + " --spec " + spec, c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("noise: B_deg_h shows only past about 1.31e+03 s; the longest allan station reaches 81.9 s: NOT "
                       "reached"),
            std::string::npos)
      << r.out;
}

// A station whose last octave reaches the tau where B shows (2800 s reach
// 1311 s) is not enough: plan check's own simulated run of it
// must determine B, or the line says NOT reached, with the run's bound.
TEST(CliFaults, PlanCheckNeverSaysReachedForATermItsRunCannotDetermine) {
  Campaign c;
  const std::string spec = c.dir.Write("b.yaml", std::string(kSpec) + "  B_deg_h: {value: 0.01}\n");
  std::string text = testing::ReadText(c.plan);
  text.replace(text.find("duration_s: 300, allan: true"), 28, "duration_s: 2800, allan: true");
  const std::string plan = c.dir.Write("long.yaml", text);
  const Result r = Gyrocal("plan check --plan " + plan + " --spec " + spec + " --format json", c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const bool determined = !j["noise"]["B_deg_h"].value("undetermined", false);
  std::string line;
  for (const auto& l : j["noise_reach"])
    if (l.get<std::string>().rfind("B_deg_h", 0) == 0) line = l;
  ASSERT_NE(line.find("the longest allan station reaches 1.31e+03 s"), std::string::npos) << line;
  if (determined) {
    EXPECT_NE(line.find(": reached"), std::string::npos) << line;
  } else {
    EXPECT_NE(line.find("but its simulated run does not determine it (bounded by "), std::string::npos) << line;
    EXPECT_NE(line.find(": NOT reached"), std::string::npos) << line;
  }
  EXPECT_FALSE(determined) << "one seed of a 2800 s station leaves B to its bound: " << j["noise"].dump();
}

// A result that rests on a fault says so at the top of the sheet.
TEST(CliFaults, TheSheetWarnsOfAFaultFirst) {
  Campaign c;
  Result r;
  c.Fit(c.Burst("burst.csv", "sf-50", 10), "", &r);
  r = Gyrocal("report --spec " + c.dir.File("fit.yaml") + " --out " + c.dir.File("s.html"), c.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::ReadText(c.dir.File("s.html"));
  const size_t warn = html.find("Warnings: these results rest on data the fit found faulty");
  ASSERT_NE(warn, std::string::npos);
  EXPECT_LT(warn, html.find("<h2>1. Scale factor</h2>"));
  EXPECT_NE(html.find("station sf-50: 10 samples beyond 10 robust sigmas", warn), std::string::npos);
  EXPECT_NE(html.find("<h2>Notes on the data</h2>"), std::string::npos);
}

// The shipped acceptance campaign with every plan rate and the output
// negated (a table counting the other way with a negated output): the rate
// stations still agree, only the Earth rate's sign is wrong, which the
// positions at IA up and down, north and south show. Refused with a hint
// about the sign, exit 2, nothing written; the campaign itself passes.
TEST(CliFaults, ARateSignConventionReversedIsRefused) {
  TempDir dir;
  const std::string source = GYROCAL_SOURCE_DIR;
  std::string plan = testing::ReadText(source + "/testplans/acceptance_campaign.yaml");
  for (size_t at = plan.find("table_rate_deg_s: "); at != std::string::npos; at = plan.find("table_rate_deg_s: ", at + 1)) {
    const size_t v = at + 18;
    if (plan[v] == '-') plan.erase(v, 1); else plan.insert(v, "-");
  }
  std::istringstream in(testing::ReadText(source + "/data/campaign/table1_campaign.csv"));
  std::string data, line;
  while (std::getline(in, line)) {
    if (line[0] != '#' && line.rfind("time_s", 0) != 0) {
      const size_t c2 = line.find(',', line.find(',') + 1);
      if (line[c2 + 1] == '-') line.erase(c2 + 1, 1); else line.insert(c2 + 1, "-");
    }
    data += line + "\n";
  }
  const std::string p = dir.Write("neg_plan.yaml", plan), d = dir.Write("neg.csv", data);
  const Result r = Gyrocal("fit --plan " + p + " --data " + d + " --out " + dir.File("n.yaml"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("neg.csv: the data fit far better with the rotation sense reversed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sign"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.File("n.yaml")));
  const Result ok = Gyrocal("fit --plan " + source + "/testplans/acceptance_campaign.yaml --data " + source +
                                "/data/campaign/table1_campaign.csv --out " + dir.File("ok.yaml"), dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("sign"), std::string::npos) << ok.err;
}


// A table 0.3% off at one station of the +/-300 deg/s pair: the
// nonlinearity and asymmetry terms absorb it (chi2 as the noise's) as an
// eps_K_nl2 no gyro has. The refusal names the station and how far it lies
// off the others' fit, not a unit slip; the same data without that station
// fit, and nothing is written.
TEST(CliFaults, AnImplausibleTermOneStationCarriesNamesTheStation) {
  const Campaign c;
  const std::string bad = c.Edited("off.csv", "sf-300", [](double, const std::string& row) {
    const size_t c2 = row.find(',', row.find(',') + 1), c3 = row.find(',', c2 + 1);
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", 1.003 * std::stod(row.substr(c2 + 1, c3 - c2 - 1)));
    return row.substr(0, c2 + 1) + text + row.substr(c3);
  });
  const std::string out = c.dir.File("off.yaml");
  const Result r = Gyrocal("fit --plan " + c.plan + " --data " + bad + " --out " + out, c.dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rests on station sf-300: without it the fit is plausible"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(1.003 times their"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("a unit or sign mistake"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  Result excluded;
  const Spec spec = c.Fit(bad, " --exclude sf-300", &excluded);
  EXPECT_LT(std::abs(Param(spec, "eps_K_ppm") + 350), 5 * Sigma(spec, "eps_K_ppm")) << excluded.err;
}

}  // namespace
}  // namespace gyrocal
