// The sheet's thermal plots: bias and scale-factor error against
// temperature with the fitted curve's 2-sigma band and the stations'
// points, the residual plots, and the hysteresis table.
#include <gtest/gtest.h>

#include <string>

#include "report/parameter_table.h"
#include "report/spec_sheet.h"
#include "report/thermal_plots.h"

namespace gyrocal {
namespace {

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// A fitted spec of three static and six rate-table stations at -20, 25 and
// 70 degC, with a covariance over the temperature curves' terms.
Spec ThermalSpec() {
  Spec s;
  s.T_ref_C = 25;
  const char* keys[] = {"eps_K_ppm", "eps_K_T1_ppm_per_C", "bias_deg_h", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2"};
  const double values[] = {100, 0.5, 0.1, 0.005, -0.0002}, sigmas[] = {2, 0.05, 0.02, 0.001, 1e-5};
  CovarianceSection c;
  c.matrix = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) {
    s.Param(keys[i]) = Estimate{values[i], sigmas[i]};
    c.parameters.push_back(keys[i]);
    c.matrix(i, i) = sigmas[i] * sigmas[i];
  }
  s.covariance = c;
  s.fit = FitSection{};
  s.fit->per_run.emplace_back();
  for (double T : {-20.0, 25.0, 70.0})
    for (double rate : {0.0, 100.0, -100.0}) {
      StationFitRow st;
      st.id = std::to_string(static_cast<int>(T)) + "/" + std::to_string(static_cast<int>(rate));
      st.bins = 1;
      st.temp_C = T;
      st.table_rate_deg_s = rate;
      st.rate_table = rate != 0;
      st.reference_rate_deg_h = rate * 3600;
      st.residual_deg_h = 0.01;
      st.normalized = 0.5;
      st.temp_rate_C_per_min = rate == 0 && T == 70 ? -1.0 : 0.0;
      s.fit->per_run.back().stations.push_back(st);
    }
  return s;
}

// The SVG whose title is `title`.
std::string Plot(const std::string& html, const std::string& title) {
  const size_t t = html.find(">" + title);
  if (t == std::string::npos) return "";
  const size_t begin = html.rfind("<svg", t), end = html.find("</svg>", t);
  return html.substr(begin, end - begin);
}

TEST(ThermalSheet, BiasAndScaleFactorPlotsCarryTheBandAndTheStations) {
  const std::string html = SpecSheetHtml(ThermalSpec(), "s.yaml", nullptr);
  const std::string bias = Plot(html, "Bias against temperature");
  ASSERT_FALSE(bias.empty());
  EXPECT_EQ(Count(bias, "class=\"sigma-band\""), 1u);
  // The band: 101 temperatures along the upper bound and back along the lower.
  const size_t p = bias.find("class=\"sigma-band\" points=\"");
  const std::string points = bias.substr(p, bias.find("\" fill", p) - p);
  EXPECT_EQ(Count(points, ","), 202u);
  EXPECT_EQ(Count(bias, "<circle"), 3u + 1u);  // three static stations and the legend's marker
  EXPECT_NE(bias.find("2-sigma band"), std::string::npos);
  const std::string sf = Plot(html, "Scale-factor error against temperature");
  ASSERT_FALSE(sf.empty());
  EXPECT_EQ(Count(sf, "class=\"sigma-band\""), 1u);
  EXPECT_EQ(Count(sf, "<circle"), 6u + 1u);  // six rate-table stations
  const std::string vs_T = Plot(html, "Residuals against temperature</text>");
  const std::string vs_rate = Plot(html, "Residuals against temperature rate");
  EXPECT_EQ(Count(vs_T, "<circle"), 9u + 1u);
  EXPECT_EQ(Count(vs_rate, "<circle"), 9u + 1u);
  EXPECT_NE(vs_rate.find("temperature rate [degC/min]"), std::string::npos);
}

TEST(ThermalSheet, UndeterminedTermLeavesTheCurveWithoutABandAndSaysWhy) {
  Spec s = ThermalSpec();
  s.Param("bias_T2_deg_h_per_C2") = Estimate{};
  s.Param("bias_T2_deg_h_per_C2").undetermined = true;
  const std::string bias = BiasTemperaturePlot(s);
  EXPECT_EQ(Count(bias, "sigma-band"), 0u);
  EXPECT_NE(bias.find("no band: bias_T2_deg_h_per_C2 undetermined"), std::string::npos);
}

TEST(ThermalSheet, HysteresisTableRoundsEachFigureToItsSigma) {
  Spec s = ThermalSpec();
  s.extra.emplace_back("thermal_hysteresis",
                       R"({"T_range_C":[5.6,44.4],"heating":{"bins":39,"rate_C_per_min":1.0},)"
                       R"("cooling":{"bins":39,"rate_C_per_min":-1.0},"measured_deg_h":{"value":1.6234,"sigma":1.0612},)"
                       R"("model_deg_h":{"value":1.5871,"sigma":0.0391},"beyond_model_deg_h":{"value":0.0363,"sigma":1.0401}})");
  const std::string html = SpecSheetHtml(s, "s.yaml", nullptr);
  EXPECT_NE(html.find("Thermal hysteresis: heating against cooling"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">1.6</td><td class=\"num\">&plusmn; 1.1</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">1.587</td><td class=\"num\">&plusmn; 0.039</td>"), std::string::npos);
  EXPECT_NE(html.find("measured over 5.6 to 44.4 degC (heating 1, cooling -1 degC/min)"), std::string::npos);
  EXPECT_EQ(SpecSheetHtml(ThermalSpec(), "s.yaml", nullptr).find("Thermal hysteresis"), std::string::npos);
  // D_Tdot not shown by the data: the model's part is 0, held, without a sigma.
  Spec held = ThermalSpec();
  held.extra.emplace_back("thermal_hysteresis",
                          R"({"T_range_C":[5.6,44.4],"heating":{"bins":39,"rate_C_per_min":1.0},)"
                          R"("cooling":{"bins":39,"rate_C_per_min":-1.0},"measured_deg_h":{"value":1.6234,"sigma":1.0612},)"
                          R"("model_deg_h":{"value":0,"sigma":0,"note":"held at 0"},)"
                          R"("beyond_model_deg_h":{"value":1.6234,"sigma":1.0612}})");
  const std::string h = SpecSheetHtml(held, "s.yaml", nullptr);
  EXPECT_NE(h.find("<td colspan=\"2\" class=\"und\">0: held at 0</td>"), std::string::npos);
  EXPECT_EQ(h.find("&plusmn; </td>"), std::string::npos);
}

// bias_T2 of a navigation FOG, 2.0771e-5 +/- 1.23e-7 deg/h/degC^2: on the
// sheet and the console in its own power of ten (it read "207.7e-07"),
// to the place of the sigma's second digit.
TEST(ThermalSheet, ASmallCoefficientReadsInItsOwnPowerOfTen) {
  Spec s = ThermalSpec();
  s.Param("bias_T2_deg_h_per_C2") = Estimate{2.0771e-5, 1.23e-7};
  const std::string html = SpecSheetHtml(s, "s.yaml", nullptr);
  EXPECT_NE(html.find("<td class=\"num\">2.077e-05</td><td class=\"num\">&plusmn; 0.012e-05</td>"),
            std::string::npos);
  const std::string table = ParameterTable(s);
  EXPECT_NE(table.find("bias_T2_deg_h_per_C2               2.077e-05    0.012e-05  deg/h/degC^2"), std::string::npos)
      << table;
  // The other rows as they were: fixed decimals.
  EXPECT_NE(table.find("bias_T1_deg_h_per_C                   0.0050       0.0010  deg/h/degC"), std::string::npos)
      << table;
  EXPECT_EQ(html.find("e-07"), std::string::npos);
}

}  // namespace
}  // namespace gyrocal
