// The console table of fitted parameters: one gyro's, and a triad's gyro
// through the same table under the gyro's own key names.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calib/triad.h"
#include "report/parameter_table.h"
#include "report/triad_table.h"

namespace gyrocal {
namespace {

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The table's line of `key`, its runs of spaces made one.
std::string Row(const std::string& table, const std::string& key) {
  const size_t at = table.find("\n" + key + " ");
  if (at == std::string::npos) return "";
  std::string out;
  for (size_t i = at + 1; i < table.size() && table[i] != '\n'; ++i)
    if (table[i] != ' ' || (out.size() && out.back() != ' ')) out += table[i];
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A triad's gyro x: theta (0.5, -1.2) mrad is ia_Y = 1e3 sin(theta_y) =
// -1.19999971 and ia_Z = -1e3 sin(theta_x) cos(theta_y) = -0.49999935 mrad
// (calib/triad.h); a g-term not shown by the data keeps the value and sigma
// of the fit that included it, and the bound; an undetermined term is named.
// Each line as one gyro's table writes it: the unit, the tested value.
TEST(ParameterTable, ATriadsGyroIsOneGyrosTableUnderItsOwnKeys) {
  TriadSpec t;
  Spec& x = t.axes[0];
  const auto set = [&](const char* key, double value, double sigma) {
    Estimate& e = x.parameters[ParamIndex(key)];
    e.value = value;
    e.sigma = sigma;
  };
  set("eps_K_ppm", 120.4, 3.2);
  set("theta_x_mrad", 0.5, 0.01);
  set("theta_y_mrad", -1.2, 0.01);
  Estimate& g = x.parameters[ParamIndex("g_IRA_deg_h_per_g")];
  g.not_significant = true;
  g.tested_value = 2.1;
  g.tested_sigma = 3.0;
  g.bound_95 = 8.0;
  x.parameters[ParamIndex("bias_T1_deg_h_per_C")].undetermined = true;
  const std::string table = TriadAxisTable(t, 0);
  const std::string g_key = TriadKey(0, ParamIndex("g_IRA_deg_h_per_g"));
  EXPECT_EQ(Row(table, "eps_K_ppm"), "eps_K_ppm 120.4 3.2 ppm") << table;
  EXPECT_EQ(Row(table, "ia_Y_mrad"), "ia_Y_mrad -1.200 0.010 mrad") << table;
  EXPECT_EQ(Row(table, "ia_Z_mrad"), "ia_Z_mrad -0.500 0.010 mrad") << table;
  EXPECT_TRUE(Has(table, "  " + g_key + "           held at 0; 2.1 +/- 3.0, |value| < 8.0 deg/h/g at 95%")) << table;
  EXPECT_TRUE(Has(table, "undetermined (no value): " + TriadKey(0, ParamIndex("bias_T1_deg_h_per_C")))) << table;
  EXPECT_FALSE(Has(table, "theta")) << table;
  EXPECT_FALSE(Has(table, "IRA")) << table;
  // One gyro's spec: the same lines under its own names.
  const std::string single = ParameterTable(x);
  EXPECT_EQ(Row(single, "theta_x_mrad"), "theta_x_mrad 0.500 0.010 mrad") << single;
  EXPECT_TRUE(Has(single, "  g_IRA_deg_h_per_g         held at 0; 2.1 +/- 3.0")) << single;
}

}  // namespace
}  // namespace gyrocal
