// Tests of pipeline/simulate_files: the one dispatch on the plan's sensor
// that `gyrocal simulate` and Python's gyrocal.simulate share. Each sensor's
// rows are the sensor's own run (so a wrong branch fails), and the checks are
// the same for every caller.
#include <gtest/gtest.h>

#include <cmath>

#include <string>
#include <vector>

#include "calib/error.h"
#include "io/calibration_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/simulate_files.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;
const std::string kPlan = kSource + "/testplans/acceptance_campaign.yaml";
const std::string kSpec = kSource + "/data/specs/table1_fog.yaml";
const std::string kTriadPlan = kSource + "/testplans/triad_12_position.yaml";
const std::string kOwnLogPlan = kSource + "/testplans/mems_triad_overnight.yaml";
const std::string kGyroNominal = kSource + "/data/specs/mems_gyro_nominal.yaml";

SimulateRequest Request(const std::string& spec, const std::string& plan, uint64_t seed) {
  SimulateRequest r;
  r.spec_path = spec, r.plan_path = plan, r.options.seed = seed;
  return r;
}

std::vector<SimulatedSample> Rows(const Simulation& s) {
  std::vector<SimulatedSample> rows;
  RunSimulation(s, [&](const SimulatedSample& row) { rows.push_back(row); });
  return rows;
}

std::string MessageOf(const SimulateRequest& r) {
  return testing::ErrorTextOf([&] { ReadSimulation(r); });
}

TEST(SimulateFiles, OneGyrosPlanIsOneGyrosRun) {
  const Simulation sim = ReadSimulation(Request(kSpec, kPlan, 3));
  EXPECT_EQ(sim.gyros, 1);
  const std::vector<SimulatedSample> rows = Rows(sim);
  const Plan plan = ReadPlan(kPlan);
  SimulateOptions options;
  options.seed = 3;
  size_t n = 0;
  SimulateRun(ReadSpec(kSpec), plan, options, [&](int64_t k, size_t si, double t_s, double v, double T_C, double) {
    ASSERT_LT(n, rows.size());
    EXPECT_EQ(rows[n].k, k);
    EXPECT_EQ(rows[n].station, si);
    EXPECT_EQ(rows[n].t_s, t_s);
    EXPECT_EQ(rows[n].output[0], v);
    EXPECT_EQ(rows[n].temp_C, T_C);
    ++n;
  });
  EXPECT_EQ(n, rows.size());
}

TEST(SimulateFiles, ATriadsPlanIsEachGyrosColumn) {
  const Simulation sim = ReadSimulation(Request(kGyroNominal, kTriadPlan, 5));
  EXPECT_EQ(sim.gyros, 3);
  EXPECT_FALSE(sim.chamber);
  const std::vector<SimulatedSample> rows = Rows(sim);
  SimulateOptions options;
  options.seed = 5;
  const Plan plan = ReadPlan(kTriadPlan);
  const TriadRun run = SimulateTriad(ReadTriadOrGyroSpec(kGyroNominal), plan, options);
  ASSERT_EQ(rows.size(), run.temp_C.size());
  for (size_t k = 0; k < rows.size(); k += 997) {
    EXPECT_EQ(rows[k].k, static_cast<int64_t>(k));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(rows[k].output[i], run.output[i][k]) << "gyro " << i << ", sample " << k;
    EXPECT_EQ(rows[k].temp_C, run.temp_C[k]);
    EXPECT_EQ(rows[k].t_s, plan.SampleTime_s(static_cast<int64_t>(k)));
  }
  EXPECT_NE(rows[0].output[0], rows[0].output[1]);  // each gyro its own noise
}

// Each gyro's noise is its own stream, across seeds too: gyro i was seeded
// seed + i, so seed 5's gyro y was seed 6's gyro x, and runs of
// consecutive seeds (a Monte Carlo, two simulated units) shared noise
// between gyros. The noise (the run less its noise-free model) of every
// gyro of seeds 5 and 6 differs from every other's.
TEST(SimulateFiles, NoTwoGyrosOfNearbySeedsShareTheirNoise) {
  const Plan plan = ReadPlan(kTriadPlan);
  const TriadSpec spec = ReadTriadOrGyroSpec(kGyroNominal);
  SimulateOptions clean;
  clean.noise = false;
  const TriadRun model = SimulateTriad(spec, plan, clean);
  std::vector<std::vector<double>> noise;
  for (uint64_t seed : {5, 6}) {
    SimulateOptions o;
    o.seed = seed;
    const TriadRun run = SimulateTriad(spec, plan, o);
    for (int i = 0; i < 3; ++i) {
      noise.emplace_back();
      for (size_t k = 0; k < 1000; ++k) noise.back().push_back(run.output[i][k] - model.output[i][k]);
    }
  }
  // The correlation of two streams' first 1000 samples: 1 for a shared
  // stream (its copies differ by the models' rounding), about +/-0.03 for
  // independent ones.
  const auto correlation = [&](size_t a, size_t b) {
    double ab = 0, aa = 0, bb = 0;
    for (size_t k = 0; k < noise[a].size(); ++k)
      ab += noise[a][k] * noise[b][k], aa += noise[a][k] * noise[a][k], bb += noise[b][k] * noise[b][k];
    return ab / std::sqrt(aa * bb);
  };
  for (size_t a = 0; a < noise.size(); ++a)
    for (size_t b = 0; b < a; ++b) EXPECT_LT(std::abs(correlation(a, b)), 0.2) << "streams " << a << " and " << b;
}

TEST(SimulateFiles, OneLogOfThePlan) {
  SimulateRequest r = Request(kGyroNominal, kOwnLogPlan, 1);
  const Simulation main_log = ReadSimulation(r);
  for (const Station& st : main_log.plan.stations) EXPECT_NE(st.id, "overnight");
  r.station = "overnight";
  const Simulation own = ReadSimulation(r);
  ASSERT_EQ(own.plan.stations.size(), 1u);
  EXPECT_EQ(own.plan.stations[0].id, "overnight");
  r.station = "nosuch";
  EXPECT_NE(MessageOf(r).find("nosuch"), std::string::npos) << MessageOf(r);
}

TEST(SimulateFiles, RefusalsNameTheFile) {
  SimulateRequest r = Request(kGyroNominal, kTriadPlan, 1);
  r.options.output = OutputKind::kPulses;  // the plan gives no S0
  EXPECT_EQ(MessageOf(r), kTriadPlan + ": pulse output needs 'S0_arcsec_per_pulse' in the plan");
  Calibration triad;
  triad.sensor = Sensor::kTriad;
  triad.path = "t.yaml";
  try {
    PrepareSimulation(triad, ReadPlan(kPlan), SimulateOptions{});
    ADD_FAILURE() << "a triad's spec was taken for one gyro's plan";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "t.yaml: a triad's spec: it needs a triad's plan (sensor: triad)");
  }
}

// A plan turning beyond the spec's full_scale_deg_s was simulated without a
// word: the stations are named (the model extrapolates there, unclipped),
// and a plan within it says nothing.
TEST(SimulateFiles, StationsBeyondTheFullScaleAreNamed) {
  const std::string fog = kSource + "/data/specs/all_terms_fog.yaml";  // full_scale_deg_s: 300
  const Simulation beyond = ReadSimulation(Request(fog, kSource + "/testplans/rate_table_scale_factor.yaml", 1));
  ASSERT_EQ(beyond.notes.size(), 1u);
  EXPECT_EQ(beyond.notes[0].rfind("station sf+400 (400 deg/s), sf-400 (-400 deg/s) turn beyond the spec's "
                                  "full_scale_deg_s 300: simulated as the model extrapolates, unclipped",
                                  0),
            0u)
      << beyond.notes[0];
  EXPECT_TRUE(ReadSimulation(Request(fog, kPlan, 1)).notes.empty());
}

}  // namespace
}  // namespace gyrocal
