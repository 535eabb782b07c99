// simulate -> compensate over the shipped plans: the inverse recovers the
// true input; the run is reproducible; the file layout follows DESIGN §4.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/compensate_csv.h"
#include "io/csv.h"
#include "calib/kinematics.h"
#include "calib/model.h"
#include "io/number.h"
#include "calib/simulate.h"
#include "fit_fixtures.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/simulate_files.h"
#include "calib/output_kind.h"

namespace gyrocal {
namespace {

using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;

// Every deterministic term non-zero (shared with the fit tests).
Spec AllTermsSpec() { return testing::AllTermsTruth(kSource); }

// The true input about IA at global sample k, computed straight from the
// kinematics (exact cos/sin) and the exact input axis.
struct Truth {
  const Plan& plan;
  const Spec& spec;
  double Input_deg_h(const Station& st, int64_t j) const {
    const double mis[2] = {spec.Blocks().mis[0], spec.Blocks().mis[1]};
    const StationKinematics kin(plan, st);
    return InertialInput_deg_h(InputAxis_RA(mis), kin.Omega_RA_deg_h(j / plan.sample_rate_hz));
  }
};

TEST(SimulateCompensate, NoiseFreeCampaignCompensatesBackToTheTrueInput) {
  TempDir dir;
  const Spec spec = AllTermsSpec();
  const Plan plan = ReadPlan(kSource + "/testplans/acceptance_campaign.yaml");
  SimulateOptions sim;
  sim.noise = false;
  SimulateToCsv(spec, plan, sim, dir.File("raw.csv"), "test");
  CompensateOptions comp;
  CompensateCsv(spec, dir.File("raw.csv"), dir.File("comp.csv"), comp, "");

  DataReader raw(dir.File("raw.csv")), out(dir.File("comp.csv"));
  const Truth truth{plan, spec};
  DataRow r, c;
  double worst = 0;
  for (const Station& st : plan.stations) {
    for (int64_t j = 0; j < st.num_samples; ++j) {
      ASSERT_TRUE(raw.Next(&r));
      ASSERT_TRUE(out.Next(&c));
      ASSERT_EQ(c.station, st.id);
      ASSERT_EQ(c.time_s, r.time_s);
      const double input = truth.Input_deg_h(st, j);
      const double scale = std::max(std::abs(input), 50.0);
      worst = std::max(worst, std::abs(c.output - input) / scale);
    }
  }
  EXPECT_FALSE(raw.Next(&r));
  EXPECT_LT(worst, 1e-12);
}

TEST(SimulateCompensate, OutputIsTheModelAndScaleFactorSignIsRight) {
  // A positive eps_K makes the output smaller than the input: on a +100 deg/s
  // station of the Table I gyro the raw output is (I + 6) / 1.002.
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const Plan plan = ReadPlan(kSource + "/testplans/rate_table_scale_factor.yaml");
  SimulateOptions sim;
  sim.noise = false;
  sim.output = OutputKind::kRateDegS;
  SimulateToCsv(spec, plan, sim, dir.File("raw.csv"), "");
  DataReader raw(dir.File("raw.csv"));
  EXPECT_EQ(raw.columns().output_kind, OutputKind::kRateDegS);
  const Truth truth{plan, spec};
  DataRow r;
  for (const Station& st : plan.stations)
    for (int64_t j = 0; j < st.num_samples; ++j) {
      ASSERT_TRUE(raw.Next(&r));
      const double input = truth.Input_deg_h(st, j);
      ASSERT_NEAR(r.output * 3600.0, (input + 6.0) / 1.002, 1e-9 * std::max(1.0, std::abs(input)));
    }
}

TEST(Simulate, FileLayoutTimelineAndTemperature) {
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  SimulateToCsv(spec, plan, SimulateOptions{}, dir.File("raw.csv"), "prov");
  DataReader raw(dir.File("raw.csv"));
  EXPECT_EQ(raw.csv().header(), (std::vector<std::string>{"time_s", "station", "rate_deg_h", "temp_C"}));
  EXPECT_EQ(raw.csv().leading_comments().at(0), "# prov");
  DataRow r;
  int64_t k = 0;
  for (const Station& st : plan.stations)
    for (int64_t j = 0; j < st.num_samples; ++j, ++k) {
      ASSERT_TRUE(raw.Next(&r));  // the reader also checks that time increases
      ASSERT_EQ(r.time_s, k / plan.sample_rate_hz);
      ASSERT_EQ(r.station, st.id);
      ASSERT_NEAR(r.temp_C, st.temp_C + st.temp_ramp_C_per_min * (j / plan.sample_rate_hz) / 60.0, 1e-12);
    }
  EXPECT_FALSE(raw.Next(&r));
}

// In memory and through the file, a simulated run gives the same bins and
// the same Allan samples, bit for bit (the file's numbers round-trip).
TEST(Simulate, InMemoryObservationsAreTheFilesBins) {
  TempDir dir;
  const Spec spec = AllTermsSpec();
  const Plan plan = ReadPlan(kSource + "/testplans/thermal_ramp.yaml");
  SimulateOptions sim;
  sim.seed = 11;
  SimulateToCsv(spec, plan, sim, dir.File("run.csv"), "");
  const Observations file = ReadObservations(plan, dir.File("run.csv"), ObservationOptions{});
  const Observations memory = SimulateObservations(spec, plan, sim, ObservationOptions{});
  ASSERT_EQ(memory.bins.size(), file.bins.size());
  ASSERT_GT(memory.bins.size(), 3u);
  for (size_t i = 0; i < file.bins.size(); ++i) {
    EXPECT_EQ(memory.bins[i].station, file.bins[i].station);
    EXPECT_EQ(memory.bins[i].samples, file.bins[i].samples);
    EXPECT_EQ(memory.bins[i].mean_output_deg_h, file.bins[i].mean_output_deg_h) << i;
    EXPECT_EQ(memory.bins[i].sample_var_deg_h2, file.bins[i].sample_var_deg_h2) << i;
    EXPECT_EQ(memory.bins[i].temp_mean_C, file.bins[i].temp_mean_C) << i;
    EXPECT_EQ(memory.bins[i].dTdt_C_per_min, file.bins[i].dTdt_C_per_min) << i;
  }
  ASSERT_EQ(memory.allan.size(), file.allan.size());
  for (size_t k = 0; k < file.allan.size(); ++k) {
    ASSERT_EQ(memory.allan[k].rate_deg_h.size(), file.allan[k].rate_deg_h.size());
    for (size_t j = 0; j < file.allan[k].rate_deg_h.size(); j += 97)
      EXPECT_EQ(memory.allan[k].rate_deg_h[j], file.allan[k].rate_deg_h[j]);
  }
}

TEST(Simulate, SeededAndReproducible) {
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const Plan plan = ReadPlan(kSource + "/testplans/misalignment.yaml");
  SimulateOptions a;
  a.seed = 42;
  SimulateToCsv(spec, plan, a, dir.File("a.csv"), "");
  SimulateToCsv(spec, plan, a, dir.File("b.csv"), "");
  a.seed = 43;
  SimulateToCsv(spec, plan, a, dir.File("c.csv"), "");
  EXPECT_EQ(testing::ReadText(dir.File("a.csv")), testing::ReadText(dir.File("b.csv")));
  EXPECT_NE(testing::ReadText(dir.File("a.csv")), testing::ReadText(dir.File("c.csv")));
}

TEST(Simulate, PulsesAreWholeCountsThatKeepTheAngle) {
  TempDir dir;
  Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const std::string plan_path = dir.Write("p.yaml", R"(gyrocal_plan: 1
site: {latitude_deg: -26.18}
sample_rate_hz: 100
S0_arcsec_per_pulse: 0.5
stations:
  - {id: a, mount: {IRA: up, IRX: east}, table_rate_deg_s: 3, duration_s: 10}
)");
  const Plan plan = ReadPlan(plan_path);
  SimulateOptions sim;
  sim.noise = false;
  sim.output = OutputKind::kPulses;
  SimulateToCsv(spec, plan, sim, dir.File("p.csv"), "");
  DataReader raw(dir.File("p.csv"));
  DataRow r;
  double total = 0, max_count = 0, min_count = 1e9;
  while (raw.Next(&r)) {
    ASSERT_EQ(r.output, std::floor(r.output));
    total += r.output;
    max_count = std::max(max_count, r.output);
    min_count = std::min(min_count, r.output);
  }
  // Output rate (3 deg/s + Earth - ... ) over 10 s, in 0.5 arcsec pulses.
  const Truth truth{plan, spec};
  const double w_out_deg_h = (truth.Input_deg_h(plan.stations[0], 0) + 6.0) / 1.002;
  const double expected = w_out_deg_h / 3600.0 * 10.0 * 3600.0 / 0.5;
  EXPECT_NEAR(total, expected, 1.0);
  EXPECT_LE(max_count - min_count, 1.0);  // counts per sample differ by at most one pulse
}

TEST(Simulate, StaticStationMeanIsTheModelWithinNoise) {
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");  // N = 0.6 deg/sqrt(h)
  const Plan plan = ReadPlan(kSource + "/testplans/six_position.yaml");
  SimulateToCsv(spec, plan, SimulateOptions{}, dir.File("raw.csv"), "");
  DataReader raw(dir.File("raw.csv"));
  const Truth truth{plan, spec};
  DataRow r;
  for (const Station& st : plan.stations) {
    double sum = 0;
    for (int64_t j = 0; j < st.num_samples; ++j) {
      ASSERT_TRUE(raw.Next(&r));
      sum += r.output;
    }
    const double expected = (truth.Input_deg_h(st, 0) + 6.0) / 1.002;
    // sigma of a T-second mean of white noise: N / sqrt(T), in deg/h: 60 N / sqrt(T_s).
    const double sigma = 60.0 * 0.6 / std::sqrt(st.duration_s) / 1.002;
    EXPECT_NEAR(sum / st.num_samples, expected, 4 * sigma) << st.id;
  }
}

TEST(Compensate, KeepsOtherColumnsCommentsAndUnit) {
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const std::string in = dir.Write("in.csv",
                                   "# lab run 7\n"
                                   "time_s,note,rate_deg_s,station\n"
                                   "0,x,1,a\n"
                                   "# operator: table stopped\n"
                                   "0.01,y y,-0.5,a\n");
  CompensateCsv(spec, in, dir.File("out.csv"), CompensateOptions{}, "");
  // eq. 27 in deg/s: I = 1.002 w - 6/3600.
  const double i0 = 1.002 * 1.0 - 6.0 / 3600.0, i1 = 1.002 * -0.5 - 6.0 / 3600.0;
  std::string text = testing::ReadText(dir.File("out.csv"));
  // The numbers (to rounding), then the rest of the text exactly.
  DataReader out(dir.File("out.csv"));
  DataRow r;
  ASSERT_TRUE(out.Next(&r));
  EXPECT_NEAR(r.output, i0, 1e-15);
  ASSERT_TRUE(out.Next(&r));
  EXPECT_NEAR(r.output, i1, 1e-15);
  const auto field = [&](const std::string& prefix) {
    const size_t at = text.find(prefix) + prefix.size();
    text.replace(at, text.find(',', at) - at, "N");
  };
  field("\n0,x,");
  field("\n0.01,y y,");
  EXPECT_EQ(text, "# lab run 7\ntime_s,note,rate_deg_s,station\n0,x,N,a\n# operator: table stopped\n0.01,y y,N,a\n");
}

TEST(Compensate, TemperatureRateFromAWindowWithinEachStation) {
  // Bias_Tdot only: a ramp of 2 degC/min in station a, then a jump to a
  // constant temperature in station b. The compensated output must be
  // -bias_Tdot * 2 in a and 0 in b, even next to the jump.
  TempDir dir;
  Spec spec;
  spec.Param("bias_Tdot_deg_h_per_C_min").value = 0.5;
  std::string csv = "time_s,station,rate_deg_h,temp_C\n";
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.1;
    const bool a = k < 1000;
    const double temp = a ? 20.0 + 2.0 * t / 60.0 : 40.0;
    csv += FormatDouble(t) + (a ? ",a," : ",b,") + "0," + FormatDouble(temp) + "\n";
  }
  const std::string in = dir.Write("in.csv", csv);
  CompensateCsv(spec, in, dir.File("out.csv"), CompensateOptions{}, "");
  DataReader out(dir.File("out.csv"));
  DataRow r;
  while (out.Next(&r)) {
    const double expected = r.station == "a" ? -0.5 * 2.0 : 0.0;
    ASSERT_NEAR(r.output, expected, 1e-9) << r.time_s;
  }
}

TEST(Compensate, FailedRunLeavesNoFileAndKeepsTheOldOne) {
  TempDir dir;
  const Spec spec = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  const std::string good = dir.Write("out.csv", "previous good result\n");
  std::string csv = "time_s,rate_deg_h\n";
  for (int k = 0; k < 100000; ++k) csv += std::to_string(k) + ",1\n";  // > 1 MiB of output before the error
  csv += "5,1\n";
  const std::string in = dir.Write("in.csv", csv);
  EXPECT_THROW(CompensateCsv(spec, in, good, CompensateOptions{}, ""), Error);
  EXPECT_EQ(testing::ReadText(good), "previous good result\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 2);  // in.csv and out.csv: no temporary left behind
}

}  // namespace
}  // namespace gyrocal
