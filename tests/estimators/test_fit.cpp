// The calibration fit: exact recovery, honest sigmas (Monte Carlo), the
// Cramer-Rao bound of plan check, what a plan determines, segmentation and
// its errors, robust loss, several runs.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io/number.h"
#include "calib/units.h"
#include "estimators/fit.h"
#include "estimators/fitted_spec.h"
#include "estimators/residuals.h"
#include "fit_fixtures.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/observations_io.h"
#include "pipeline/simulate_files.h"

namespace gyrocal {
namespace {

using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;

Plan Campaign() { return ReadPlan(kSource + "/testplans/acceptance_campaign.yaml"); }

// A table that really turns 25 ppm faster than commanded, logged with its
// encoder rate: eps_K rests on the measured rate and comes out true. Without
// the column the same data gives eps_K 25 ppm low, which is why it matters.
// The parameters a FOG campaign determines: all but the g-terms, which a
// tactical gyro's model leaves out.
constexpr size_t kTestedParams = kFirstGParam;

TEST(Fit, MeasuredTableRateIsTheReference) {
  TempDir dir;
  Spec truth = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  // This plan cannot determine the misalignment, so the fit holds it at 0:
  // a gyro without any (its cos loss would be another 25 ppm).
  truth.Param("theta_x_mrad").value = truth.Param("theta_y_mrad").value = 0;
  const Plan commanded = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  Plan actual = commanded;
  for (Station& st : actual.stations) st.table_rate_deg_s *= 1.0 + 25e-6;
  SimulateOptions sim;
  sim.noise = false;
  SimulateToCsv(truth, actual, sim, dir.File("sim.csv"), "");
  // The controller's encoder column: each station's true rate.
  std::istringstream in(testing::ReadText(dir.File("sim.csv")));
  std::string with_rate, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("time_s", 0) == 0) {
      with_rate += line + ",table_rate_deg_s\n";
      continue;
    }
    const size_t a = line.find(','), b = line.find(',', a + 1);
    const int si = actual.FindStation(line.substr(a + 1, b - a - 1));
    with_rate += line + "," + FormatDouble(actual.stations[si].table_rate_deg_s) + "\n";
  }
  const std::string measured = dir.Write("measured.csv", with_rate);
  const Spec nominal = testing::NoiseOnlyNominal(truth);  // noise-free data: the noise model from the nominal
  auto eps_K = [&](const std::string& path, bool* had_rate) {
    Observations obs;
    const FitResult f = testing::FitFile(commanded, path, &nominal, &obs);
    *had_rate = obs.had_table_rate;
    EXPECT_TRUE(f.converged) << f.solver_report;
    return testing::FittedValue(f, "eps_K_ppm");
  };
  bool had = false;
  EXPECT_NEAR(eps_K(measured, &had), 2000.0, 0.01);
  EXPECT_TRUE(had);
  EXPECT_NEAR(eps_K(dir.File("sim.csv"), &had), 2000.0 - 25.0 * 1.002, 0.05);  // the commanded rate: 25 ppm off
  EXPECT_FALSE(had);
}

TEST(Fit, NoiseFreeCampaignFitsBackToTheTruth) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  const FitResult f = testing::SimulateAndFit(truth, plan, 1, &nominal, dir.File("d.csv"), /*noise=*/false);
  ASSERT_TRUE(f.converged) << f.solver_report;
  // The campaign determines every parameter of a gyro without g-terms
  // (a tactical plan's model has none).
  ASSERT_EQ(f.id.determined.size(), static_cast<size_t>(kFirstGParam));
  Spec fitted;
  fitted.SetBlocks(f.blocks);
  for (int k = 0; k < kFirstGParam; ++k) {
    const double t = truth.parameters[k].value;
    EXPECT_NEAR(fitted.parameters[k].value, t, 1e-8 * std::abs(t)) << kParams[k].key;
  }
}

TEST(Fit, TwoNodeTemperatureRuleIsExactForTheBiasTerms) {
  // A 1 degC/min ramp, static: the bin mean of the simulated output equals
  // the prediction at the truth to rounding, though T^2 varies in the bin.
  TempDir dir;
  Spec truth;
  truth.Param("bias_deg_h").value = 2;
  truth.Param("bias_T2_deg_h_per_C2").value = 0.5;  // large, so a one-node rule would be visibly off
  truth.Param("bias_Tdot_deg_h_per_C_min").value = 3;
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  SimulateOptions sim;
  sim.noise = false;
  SimulateToCsv(truth, plan, sim, dir.File("d.csv"), "");
  const Observations obs = ReadObservations(plan, dir.File("d.csv"), ObservationOptions{});
  ASSERT_GT(obs.bins.size(), 70u);  // 2 x 2395 s in 60 s bins
  const ModelBlocks b = truth.Blocks();
  for (const Bin& bin : obs.bins) {
    EXPECT_NEAR(bin.dTdt_C_per_min, plan.stations[bin.station].temp_ramp_C_per_min, 1e-9);
    EXPECT_NEAR(bin.temp_spread_C, 1.0 / std::sqrt(12.0) * std::sqrt(1.0 - 1.0 / (bin.samples * double(bin.samples))) *
                                        bin.samples / 6000.0,
                1e-9);  // a 1 degC/min line over n samples at 100 Hz
    const double predicted = PredictBin_deg_h(b.sf, b.bias, b.mis, bin, 25.0, 1.0);
    // Rounding only: the bias terms reach 200 deg/h over the ramp, 1e-9 is 5e-12 of that.
    EXPECT_NEAR(bin.mean_output_deg_h, predicted, 1e-9);
    // A one-node rule (the model at the mean temperature) misses the
    // T^2 variance by bias_T2 * spread^2.
    Bin one = bin;
    one.temp_spread_C = 0;
    EXPECT_NEAR(predicted - PredictBin_deg_h(b.sf, b.bias, b.mis, one, 25.0, 1.0),
                0.5 * bin.temp_spread_C * bin.temp_spread_C, 1e-9);
  }
}

// Normalized errors (estimate - truth) / sigma over seeds.
struct Scatter {
  std::array<double, kParams.size()> sum{}, sum2{};
  int n = 0;
  void Add(const FitResult& f, const Spec& truth) {
    Spec fitted;
    fitted.SetBlocks(f.blocks);
    for (size_t k = 0; k < kTestedParams; ++k) {
      const double z = (fitted.parameters[k].value - truth.parameters[k].value) / *f.sigma[k];
      sum[k] += z;
      sum2[k] += z * z;
    }
    ++n;
  }
  double Mean(size_t k) const { return sum[k] / n; }
  double Sd(size_t k) const { return std::sqrt(sum2[k] / n - Mean(k) * Mean(k)); }
};

// 20 seeds: bounds that still catch a sigma off by 2x (the validation
// program in bench/ runs 200 seeds against the [0.85, 1.15] bounds).
void ExpectHonestSigmas(const Scatter& s) {
  double pooled = 0;
  for (size_t k = 0; k < kTestedParams; ++k) {
    EXPECT_LT(std::abs(s.Mean(k)), 0.7) << kParams[k].key;
    EXPECT_GT(s.Sd(k), 0.6) << kParams[k].key;
    EXPECT_LT(s.Sd(k), 1.5) << kParams[k].key;
    pooled += s.sum2[k];
  }
  pooled = std::sqrt(pooled / (s.n * kTestedParams));
  EXPECT_GT(pooled, 0.85);
  EXPECT_LT(pooled, 1.15);
}

TEST(Fit, SigmasMatchTheScatterOverSeedsWhiteNoise) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);  // N = 0.6 deg/sqrt(h)
  const Plan plan = Campaign();
  Scatter with_nominal, from_scatter;
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SimulateOptions sim;
    sim.seed = 1000 + seed;
    SimulateToCsv(truth, plan, sim, dir.File("d.csv"), "");
    const Observations obs = ReadObservations(plan, dir.File("d.csv"), ObservationOptions{});
    const double fs = units::DegSToDegH(300);
    const FitResult a = FitBins(plan, obs.bins, &nominal, 25, fs, testing::AllTerms());
    const FitResult b = FitBins(plan, obs.bins, nullptr, 25, fs, testing::AllTerms());
    ASSERT_TRUE(a.converged && b.converged);
    ASSERT_EQ(a.id.determined.size(), kTestedParams);
    ASSERT_EQ(b.id.determined.size(), kTestedParams);
    with_nominal.Add(a, truth);
    from_scatter.Add(b, truth);
  }
  ExpectHonestSigmas(with_nominal);
  ExpectHonestSigmas(from_scatter);
}

TEST(Fit, SigmasMatchTheScatterWithAGaussMarkovTerm) {
  // Table I's correlation time T_c = 1000 s with sigma_M = 2 deg/h: the
  // Markov term is correlated across stations, and the fit's full
  // covariance of the bin means must account for it.
  TempDir dir;
  Spec truth = testing::AllTermsTruth(kSource);
  truth.noise[kMarkovSigma_deg_h].value = 2.0;
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  Scatter s;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const FitResult f = testing::SimulateAndFit(truth, plan, 2000 + seed, &nominal, dir.File("d.csv"));
    ASSERT_TRUE(f.converged);
    ASSERT_EQ(f.id.determined.size(), kTestedParams);
    s.Add(f, truth);
  }
  ExpectHonestSigmas(s);
}

TEST(Fit, SigmaTwiceTooSmallWouldBeCaught) {
  // The bounds of ExpectHonestSigmas are not vacuous: halving every sigma of
  // a correct fit must break them.
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  Scatter halved;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    FitResult f = testing::SimulateAndFit(truth, plan, 3000 + seed, &nominal, dir.File("d.csv"));
    for (auto& sg : f.sigma) *sg *= 0.5;
    halved.Add(f, truth);
  }
  double pooled = 0;
  for (size_t k = 0; k < kTestedParams; ++k) pooled += halved.sum2[k];
  pooled = std::sqrt(pooled / (halved.n * kTestedParams));
  EXPECT_GT(pooled, 1.5);
}

TEST(Fit, ErrorsNearTheCramerRaoBoundOfPlanCheck) {
  // White noise: the RMS error over seeds is the plan check's predicted
  // sigma (40 seeds here: each parameter within 40%, all of them pooled
  // within 12%; the validation program runs 200 seeds).
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  Spec at_truth = truth;  // plan check at the true values, noise of the truth
  const PlanCheck check = CheckPlan(plan, at_truth, ObservationOptions{});
  std::array<double, kParams.size()> se{};
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    const FitResult f = testing::SimulateAndFit(truth, plan, 4000 + seed, &nominal, dir.File("d.csv"));
    Spec fitted;
    fitted.SetBlocks(f.blocks);
    for (size_t k = 0; k < kTestedParams; ++k)
      se[k] += std::pow(fitted.parameters[k].value - truth.parameters[k].value, 2) / seeds;
  }
  double pooled = 0;
  for (size_t k = 0; k < kTestedParams; ++k) {
    ASSERT_TRUE(check.sigma[k]) << kParams[k].key;
    EXPECT_NEAR(std::sqrt(se[k]) / *check.sigma[k], 1.0, 0.4) << kParams[k].key;
    pooled += se[k] / std::pow(*check.sigma[k], 2) / kTestedParams;
  }
  EXPECT_NEAR(std::sqrt(pooled), 1.0, 0.12);
}

TEST(PlanCheck, RateStationsAloneCannotDetermineMisalignment) {
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const PlanCheck c = CheckPlan(ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml"), spec, {});
  EXPECT_FALSE(c.sigma[ParamIndex("theta_x_mrad")]);
  EXPECT_FALSE(c.sigma[ParamIndex("theta_y_mrad")]);
  EXPECT_FALSE(c.sigma[ParamIndex("bias_T1_deg_h_per_C")]);  // one temperature
  ASSERT_TRUE(c.sigma[ParamIndex("eps_K_ppm")]);
  // Hand check of the order of magnitude: 13 stations of 55 s at N = 0.6
  // deg/sqrt(h) -> sigma of a station mean 60*0.6/sqrt(55) = 4.85 deg/h; the
  // scale factor from rates up to 1.44e6 deg/h is a few ppm.
  EXPECT_GT(*c.sigma[ParamIndex("eps_K_ppm")], 1.0);
  EXPECT_LT(*c.sigma[ParamIndex("eps_K_ppm")], 10.0);
  ASSERT_TRUE(c.sigma[ParamIndex("bias_deg_h")]);
}

TEST(PlanCheck, MisalignmentPlanGivesBothThetasWithTheClosedFormSigma) {
  // Each IRX-up/IRY-up station at |w| = 300 deg/s = 1.08e6 deg/h sees
  // theta * w; two stations (+w, -w) per angle, 55 s each after settling:
  // sigma_theta = sigma_mean / (w sqrt(2)), sigma_mean = 60 N / sqrt(55 s).
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const PlanCheck c = CheckPlan(ReadPlan(kSource + "/testplans/misalignment.yaml"), spec, {});
  const double sigma_mean = 60 * 0.6 / std::sqrt(55.0);
  const double expected_mrad = sigma_mean / (1.08e6 * std::sqrt(2.0)) * 1e3;
  ASSERT_TRUE(c.sigma[ParamIndex("theta_x_mrad")]);
  ASSERT_TRUE(c.sigma[ParamIndex("theta_y_mrad")]);
  EXPECT_NEAR(*c.sigma[ParamIndex("theta_x_mrad")] / expected_mrad, 1.0, 0.02);
  EXPECT_NEAR(*c.sigma[ParamIndex("theta_y_mrad")] / expected_mrad, 1.0, 0.02);
  EXPECT_FALSE(c.sigma[ParamIndex("eps_K_ppm")]);  // a combination of the thetas here
}

TEST(Observations, TimelineWithoutStationColumnGivesTheSameBins) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Plan plan = ReadPlan(kSource + "/testplans/misalignment.yaml");
  SimulateToCsv(truth, plan, SimulateOptions{}, dir.File("with.csv"), "");
  // Drop the station column.
  std::ifstream in(dir.File("with.csv"));
  std::ofstream out(dir.File("without.csv"));
  std::string line;
  while (std::getline(in, line)) {
    if (line[0] == '#') continue;
    const size_t a = line.find(','), b = line.find(',', a + 1);
    out << line.substr(0, a) << line.substr(b) << "\n";
  }
  out.close();
  const auto x = ReadObservations(plan, dir.File("with.csv"), {}).bins;
  const auto y = ReadObservations(plan, dir.File("without.csv"), {}).bins;
  ASSERT_EQ(x.size(), y.size());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].station, y[i].station);
    EXPECT_EQ(x[i].samples, y[i].samples);
    EXPECT_EQ(x[i].mean_output_deg_h, y[i].mean_output_deg_h);
  }
}

class ObservationErrors : public ::testing::Test {
 protected:
  TempDir dir;
  Plan plan = ReadPlan(kSource + "/testplans/misalignment.yaml");
  std::string Simulated() {
    SimulateToCsv(testing::AllTermsTruth(kSource), plan, SimulateOptions{}, dir.File("d.csv"), "");
    return testing::ReadText(dir.File("d.csv"));
  }
  // Writes text, reads it as observations, expects the error.
  void Expect(const std::string& text, int line, const std::string& what) {
    const std::string path = dir.Write("e.csv", text);
    testing::ExpectError([&] { ReadObservations(plan, path, {}); }, path, line, what);
  }
};

TEST_F(ObservationErrors, UnknownStation) {
  std::string t = Simulated();
  t.replace(t.find("irx-up-300"), 10, "irx-up-301");
  Expect(t, 6002, "station 'irx-up-301' is not in the plan");
}

// A few dropped samples (isolated, and five in a row) are bridged and
// counted; a station run longer than planned, or down to half, is what the
// data holds.
TEST_F(ObservationErrors, DroppedSamplesAndHoldsOfAnotherLength) {
  std::string t = Simulated();
  auto erase_row = [&](int row) {  // row 0 is the first data row (line 2)
    size_t a = 0;
    for (int i = 0; i < row + 1; ++i) a = t.find('\n', a) + 1;
    t.erase(a, t.find('\n', a) + 1 - a);
  };
  erase_row(700);                                 // one in irx-up+300
  for (int k = 0; k < 5; ++k) erase_row(3000);    // five in a row
  erase_row(6500);                                // one in irx-up-300
  const std::string path = dir.Write("drops.csv", t);
  const Observations obs = ReadObservations(plan, path, {});
  ASSERT_EQ(obs.missing_samples.size(), plan.stations.size());
  EXPECT_EQ(obs.missing_samples[0], 6);
  EXPECT_EQ(obs.missing_samples[1], 1);
  EXPECT_EQ(obs.missing_samples[2], 0);
  int64_t used = 0;
  for (const Bin& b : obs.bins)
    if (b.station == 0) used += b.samples;
  EXPECT_EQ(used, 6000 - 500 - 6);  // the settle time's 500, and the six missing
  // The same 60 s of the first station against plans of 40 s and 110 s: what
  // the data holds counts; against 130 s it is under half.
  for (double planned_s : {40.0, 110.0, 130.0}) {
    Plan other = plan;
    other.stations[0].duration_s = planned_s;
    other.stations[0].num_samples = static_cast<int64_t>(planned_s * other.sample_rate_hz);
    if (planned_s < 120) {
      EXPECT_NO_THROW(ReadObservations(other, path, {})) << planned_s;
    } else {
      testing::ExpectError([&] { ReadObservations(other, path, {}); }, path, 2,
                           "station 'irx-up+300' holds 6000 samples (60 s), under half of the plan's 130 s");
    }
  }
}

// A gap longer than a fit bridges (0.51 s: 50 samples) is not refused: it
// is named as the station's fault, the bins use the samples either side,
// and no successive difference spans it.
TEST_F(ObservationErrors, GapInsideAStationIsNamedAndBinnedAround) {
  std::string t = Simulated();
  // Remove rows 1000..1049 of the first station (t = 10 to 10.49 s).
  size_t a = 0;
  for (int i = 0; i < 1001; ++i) a = t.find('\n', a) + 1;
  size_t b = a;
  for (int i = 0; i < 50; ++i) b = t.find('\n', b) + 1;
  t.erase(a, b - a);
  const Observations obs = ReadObservations(plan, dir.Write("gap.csv", t), {});
  ASSERT_EQ(obs.faults.size(), plan.stations.size());
  ASSERT_EQ(obs.faults[0].gaps_s.size(), 1u);
  EXPECT_NEAR(obs.faults[0].gaps_s[0][0], 9.99, 1e-9);
  EXPECT_NEAR(obs.faults[0].gaps_s[0][1], 10.5, 1e-9);
  EXPECT_EQ(obs.missing_samples[0], 0);  // not bridged
  EXPECT_TRUE(obs.faults[1].gaps_s.empty());
  int64_t used = 0;
  for (const Bin& bin : obs.bins)
    if (bin.station == 0) used += bin.samples;
  EXPECT_EQ(used, 6000 - 500 - 50);
}

TEST_F(ObservationErrors, DataShorterThanAStationAndMissingStations) {
  std::string t = Simulated();
  // Keep the header and 8000 rows: the second station holds a third of its
  // 60 s, under the half a fit needs (half or more is fine: the data's
  // length counts, not the plan's).
  size_t a = 0;
  for (int i = 0; i < 8001; ++i) a = t.find('\n', a) + 1;  // header + 8000 rows
  Expect(t.substr(0, a), 6002,
         "station 'irx-up-300' holds 2000 samples (20 s), under half of the plan's 60 s (6000 samples)");
  a = 0;
  for (int i = 0; i < 12001; ++i) a = t.find('\n', a) + 1;  // two whole stations
  Expect(t.substr(0, a), 0, "stations of the plan missing from the data: iry-up+300, iry-up-300");
}

TEST_F(ObservationErrors, StationMetTwiceAndTableRateMismatch) {
  std::string t = Simulated();
  const size_t at = t.rfind("iry-up-300");
  t.replace(at, 10, "irx-up+300");
  Expect(t, 24001, "station 'irx-up+300' appears again after other stations");
}

TEST_F(ObservationErrors, TableRateColumnDisagreesWithThePlan) {
  plan = ReadPlan(dir.Write("p.yaml", "gyrocal_plan: 1\nsite: {latitude_deg: 0}\nsample_rate_hz: 10\nsettle_s: 0\n"
                                      "stations:\n  - {id: a, mount: {IRA: up, IRX: east}, table_rate_deg_s: 100, duration_s: 1}\n"
                                      "  - {id: b, mount: {IRA: up, IRX: east}, table_rate_deg_s: -100, duration_s: 1}\n"));
  std::string t = "time_s,rate_deg_h,table_rate_deg_s\n";
  for (int k = 0; k < 20; ++k) t += FormatDouble(k * 0.1) + ",1," + (k < 10 ? "100" : "100") + "\n";
  Expect(t, 12, "station 'b': the data's table_rate_deg_s averages 100 deg/s, the plan says -100");
}

// A gyro with 50 ppm asymmetry and no nonlinearity. One least-squares line
// through both signs (the IEEE 952 figure) absorbs the asymmetry into its
// intercept, which shows large at the small rates: the figure equals that of
// the noise-free outputs computed here by hand. A line for each sign takes
// the asymmetry out and leaves no more than the noise. The asymmetry figure
// is (K+ - K-)/mean: -eps_K_asym for this model (a positive eps_K lowers the
// output).
TEST(Ieee952, NonlinearityBothWaysWithTheNoiseFloor) {
  TempDir dir;
  Spec truth = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  truth.Param("eps_K_asym_ppm").value = 50;
  truth.Param("theta_x_mrad").value = truth.Param("theta_y_mrad").value = 0.0;
  truth.noise[kN_deg_rt_h].value = 0.05;
  const Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const FitResult f = testing::SimulateAndFit(truth, plan, 4, &nominal, dir.File("a.csv"));
  ASSERT_TRUE(f.ieee952.available) << f.solver_report;
  // The noise-free station outputs about IRA (table rate; Earth rate and bias
  // are constant, so they go into the intercept), and their one-line figure.
  std::vector<double> x, y;
  for (const Station& st : plan.stations) {
    if (st.table_rate_deg_s == 0) continue;
    const double in = units::DegSToDegH(st.table_rate_deg_s);
    x.push_back(in);
    y.push_back(in / (1 + 1e-6 * (2000.0 + 25.0 * (in > 0 ? 1 : -1))));
  }
  const double n = double(x.size());
  double xm = 0, ym = 0, sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i) xm += x[i] / n, ym += y[i] / n;
  for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - xm) * (y[i] - ym), sxx += (x[i] - xm) * (x[i] - xm);
  const double k = sxy / sxx, a = ym - k * xm;
  double expected_ppm = 0;
  for (size_t i = 0; i < x.size(); ++i) expected_ppm = std::max(expected_ppm, 1e6 * std::abs(y[i] - a - k * x[i]) / std::abs(y[i]));
  const Ieee952Figures& g = f.ieee952;
  EXPECT_GT(expected_ppm, 100.0);  // what a customer would read as nonlinearity
  EXPECT_NEAR(g.nonlinearity_ppm, expected_ppm, 3 * g.nonlinearity_floor_ppm);
  EXPECT_GT(g.nonlinearity_ppm, 10 * g.nonlinearity_floor_ppm);
  ASSERT_TRUE(g.separate_lines_available);
  EXPECT_LT(g.nonlinearity_separate_ppm, 3 * g.nonlinearity_floor_ppm);
  // The floor: the 1 deg/s station's sigma (N = 0.05 deg/sqrt(h) over its
  // 55 s after settling: 0.40 deg/h) over its 3600 deg/h output, 112 ppm.
  EXPECT_NEAR(g.nonlinearity_floor_ppm, 1e6 * 0.05 * 60 / std::sqrt(55.0) / 3600 / (1 + 2025e-6), 1.0);
  ASSERT_TRUE(g.asymmetry_available);
  EXPECT_NEAR(g.asymmetry_ppm, -50.0, 4 * g.asymmetry_sigma_ppm);
  // The spec section names them and flags the figure that is only noise.
  Spec fitted;
  fitted.SetBlocks(f.blocks);
  fitted.Param("theta_x_mrad").value = 2.0;
  fitted.Param("theta_x_mrad").sigma = 0.01;
  const Ieee952Section s = Ieee952Of(g, fitted);
  EXPECT_FALSE(s.nonlinearity_ppm.WithinNoise());
  EXPECT_TRUE(s.nonlinearity_separate_ppm.WithinNoise());
  ASSERT_TRUE(s.cos_loss_ppm.has_value());
  EXPECT_NEAR(*s.cos_loss_ppm, 1e6 * (1 / std::cos(2e-3) - 1), 1e-9);  // 2.0 ppm
  EXPECT_NE(s.scale_factor_error_ppm.note.find("about IRA"), std::string::npos);
}

TEST(FitReport, SeveralRunsGiveRepeatability) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  std::vector<RunFit> runs;
  for (uint64_t seed : {11, 12, 13}) {
    RunFit r;
    SimulateOptions sim;
    sim.seed = seed;
    SimulateToCsv(truth, plan, sim, dir.File("d.csv"), "");
    r.observations = ReadObservations(plan, dir.File("d.csv"), {});
    r.fit = FitBins(plan, r.observations.bins, &nominal, 25, units::DegSToDegH(300), testing::AllTerms());
    runs.push_back(r);
  }
  const CampaignEstimate e = CombineRuns(runs);
  ASSERT_TRUE(e.bias_repeatability_deg_h);
  // Repeatability is the standard deviation of the three runs' biases.
  double m = 0, v = 0;
  const int kb = ParamIndex("bias_deg_h");
  for (const auto& r : runs) m += r.fit.blocks.bias[kBias_deg_h] / 3;
  for (const auto& r : runs) v += std::pow(r.fit.blocks.bias[kBias_deg_h] - m, 2) / 2;
  EXPECT_NEAR(*e.bias_repeatability_deg_h, std::sqrt(v), 1e-12);
  EXPECT_NEAR(e.parameters[kb].value, m, 1e-12);
  EXPECT_GE(*e.parameters[kb].sigma, std::sqrt(v / 3) - 1e-15);
  const Spec spec = MakeFittedSpec(plan, &nominal, runs, e, 300, Provenance{}, testing::AllTerms());
  ASSERT_TRUE(spec.fit && spec.provenance);
  EXPECT_EQ(spec.fit->per_run.size(), 3u);
  EXPECT_EQ(spec.fit->runs, 3);
  EXPECT_EQ(spec.provenance->data.size(), 3u);
}

TEST(Fit, RobustLossDownweightsAnOutlierStation) {
  TempDir dir;
  const Spec truth = testing::AllTermsTruth(kSource);
  const Spec nominal = testing::NoiseOnlyNominal(truth);
  const Plan plan = Campaign();
  SimulateOptions sim;
  sim.seed = 5;
  SimulateToCsv(truth, plan, sim, dir.File("d.csv"), "");
  Observations obs = ReadObservations(plan, dir.File("d.csv"), {});
  const int pos_north = plan.FindStation("pos-north");
  for (Bin& b : obs.bins)
    if (b.station == pos_north) b.mean_output_deg_h += 200.0;  // a disturbed station: ~60 sigma
  FitOptions huber = testing::AllTerms();
  huber.loss = FitOptions::Loss::kHuber;
  const FitResult plain = FitBins(plan, obs.bins, &nominal, 25, units::DegSToDegH(300), testing::AllTerms());
  const FitResult robust = FitBins(plan, obs.bins, &nominal, 25, units::DegSToDegH(300), huber);
  ASSERT_TRUE(plain.converged && robust.converged) << plain.solver_report << " | " << robust.solver_report;
  for (const auto& s : robust.stations) EXPECT_EQ(s.downweighted, s.id == "pos-north") << s.id;
  EXPECT_LT(std::abs(robust.blocks.bias[kBias_deg_h] - 6.0), std::abs(plain.blocks.bias[kBias_deg_h] - 6.0));
  EXPECT_GT(plain.sigma_scale, 1.0);  // chi2/dof betrays the outlier without the loss
}

}  // namespace
}  // namespace gyrocal
