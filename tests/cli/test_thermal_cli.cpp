// Thermal figures end to end: a simulated heating and cooling ramp fitted,
// its spec's hysteresis and temperature spans, the sheet's thermal plots,
// and the thermal limits of gyrocal accept.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/gyrocal_runner.h"
#include "io/spec_io.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

using testing::Gyrocal;
using testing::Result;
using testing::TempDir;
const std::string kSource = GYROCAL_SOURCE_DIR;

// testplans/thermal_ramp.yaml (5 to 45 degC and back at 1 degC/min)
// simulated with the all-terms gyro and fitted.
std::string FittedRamp(const TempDir& dir) {
  const std::string plan = kSource + "/testplans/thermal_ramp.yaml";
  Result r = Gyrocal("simulate --spec " + kSource + "/data/specs/all_terms_fog.yaml --plan " + plan + " --out " +
                         dir.File("d.csv") + " --seed 5",
                     dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = Gyrocal("fit --plan " + plan + " --data " + dir.File("d.csv") + " --out " + dir.File("s.yaml"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return dir.File("s.yaml");
}

TEST(CliThermal, RampFitWritesHysteresisAndSpansAndTheSheetShowsThem) {
  TempDir dir;
  const std::string spec_path = FittedRamp(dir);
  const std::string text = testing::ReadText(spec_path);
  EXPECT_NE(text.find("thermal_hysteresis:"), std::string::npos);
  EXPECT_NE(text.find("measured_deg_h:"), std::string::npos);
  EXPECT_NE(text.find("temp_span_C:"), std::string::npos);
  EXPECT_NE(text.find("temp_rate_C_per_min:"), std::string::npos);
  const Spec s = ReadSpec(spec_path);
  ASSERT_TRUE(s.fit);
  for (const StationFitRow& st : s.fit->First()->stations) {
    ASSERT_TRUE(st.temp_span_C) << st.id;
    EXPECT_NEAR((*st.temp_span_C)[0], 5.0, 0.2) << st.id;   // from 5 (plus the settle) ...
    EXPECT_NEAR((*st.temp_span_C)[1], 45.0, 0.2) << st.id;  // ... to 45 degC
    EXPECT_NEAR(std::abs(st.temp_rate_C_per_min), 1.0, 1e-6) << st.id;
    // 2395 s of samples in 60 s bins, cut into 8 runs of consecutive bins.
    ASSERT_EQ(st.temp_segments.size(), 8u) << st.id;
    int bins = 0;
    for (const auto& g : st.temp_segments) {
      bins += g.bins;
      EXPECT_GT(g.sigma_deg_h, 0.0);
      EXPECT_NEAR(std::abs(g.temp_rate_C_per_min), 1.0, 1e-6);
    }
    EXPECT_EQ(bins, st.bins) << st.id;
    // The runs go with the ramp: rising temperatures while heating.
    EXPECT_EQ(st.temp_segments.front().temp_C < st.temp_segments.back().temp_C, st.temp_rate_C_per_min > 0) << st.id;
  }
  Result r = Gyrocal("report --spec " + spec_path + " --out " + dir.File("sheet.html"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::ReadText(dir.File("sheet.html"));
  EXPECT_NE(html.find("Thermal hysteresis: heating against cooling"), std::string::npos);
  EXPECT_NE(html.find("class=\"sigma-band\""), std::string::npos);
  EXPECT_NE(html.find("Residuals against temperature rate"), std::string::npos);
  EXPECT_NE(html.find("ramp segment, 1-sigma"), std::string::npos);
}

TEST(CliThermal, AcceptJudgesTheCurveOverTheRangeAndNamesExtrapolation) {
  TempDir dir;
  const std::string spec_path = FittedRamp(dir);
  const std::string inside = dir.Write("in.yaml",
                                       "gyrocal_limits: 1\nlimits:\n"
                                       "  bias_over_temperature_deg_h: {max_abs: 100, T_range_C: [10, 40]}\n"
                                       "decision: {on_warning: report}\n");
  Result r = Gyrocal("accept --spec " + spec_path + " --limits " + inside + " --report " + dir.File("r.md"), dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("worst point of the fitted curve over [10, 40] degC at T = "), std::string::npos) << r.out;
  EXPECT_NE(testing::ReadText(dir.File("r.md")).find("\\|x\\| \\<= 100 deg/h over \\[10, 40\\] degC"), std::string::npos);
  const std::string wide = dir.Write("wide.yaml",
                                     "gyrocal_limits: 1\nlimits:\n"
                                     "  bias_over_temperature_deg_h: {max_abs: 100, T_range_C: [-40, 70]}\n"
                                     "decision: {on_warning: report}\n");
  r = Gyrocal("accept --spec " + spec_path + " --limits " + wide, dir);
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("extrapolated: the range [-40, 70] degC reaches beyond the temperatures the fit saw"),
            std::string::npos)
      << r.out;
  // A ramp plan has no rate: the scale-factor curve is undetermined, named.
  const std::string sf = dir.Write("sf.yaml",
                                   "gyrocal_limits: 1\nlimits:\n"
                                   "  scale_factor_error_over_temperature_ppm: {max_abs: 5000, T_range_C: [10, 40]}\n");
  r = Gyrocal("accept --spec " + spec_path + " --limits " + sf, dir);
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("eps_K_ppm is undetermined"), std::string::npos) << r.out;
}

TEST(CliThermal, BadTemperatureRangeIsAnInputError) {
  TempDir dir;
  const std::string spec_path = FittedRamp(dir);
  const std::string bad = dir.Write("bad.yaml",
                                    "gyrocal_limits: 1\nlimits:\n"
                                    "  bias_over_temperature_deg_h: {max_abs: 1, T_range_C: [70, -40]}\n");
  const Result r = Gyrocal("accept --spec " + spec_path + " --limits " + bad + " --report " + dir.File("r.md"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "gyrocal: " + bad +
                       ":3: limit on 'bias_over_temperature_deg_h': T_range_C [70, -40] must have T0 < T1\n");
  EXPECT_FALSE(std::filesystem::exists(dir.File("r.md")));
}

}  // namespace
}  // namespace gyrocal
