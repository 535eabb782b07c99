// Rounding to the uncertainty: hand-worked cases of every branch.
#include <gtest/gtest.h>

#include "report/rounding.h"

namespace gyrocal {
namespace {

void Expect(double value, std::optional<double> sigma, const std::string& v, const std::string& s) {
  const Rounded r = RoundToSigma(value, sigma);
  EXPECT_EQ(r.value, v) << value;
  EXPECT_EQ(r.sigma, s) << value;
}

TEST(Rounding, TwoDigitsOfSigmaAndTheValueToTheSamePlace) {
  Expect(5.387229, 0.559, "5.39", "0.56");        // the sheet's bias line
  Expect(2000.0412, 3.71, "2000.0", "3.7");
  Expect(-0.0049, 0.052, "-0.005", "0.052");
  Expect(12345, 1234, "12300", "1200");
  Expect(0.1234, 0.0996, "0.12", "0.10");          // 0.0996 carries to 0.10, two digits
  Expect(1.0, 0.95, "1.00", "0.95");
  Expect(1.0, 9.96, "1", "10");
  Expect(-0.0001, 0.05, "0.000", "0.050");         // no "-0.000"
  Expect(0.99797843, 3.01e-6, "0.9979784", "0.0000030");  // a scale factor
}

TEST(Rounding, FarFromOneInTheLargersPowerOfTen) {
  Expect(1.23e-8, 5.03e-8, "1.2e-08", "5.0e-08");  // was "+/- 5.03e-" / "08" on the sheet
  Expect(-3.0e-10, 5.0e-8, "0.0e-08", "5.0e-08");
  // The value larger than its sigma: its own power of ten, so the mantissa
  // reads 1 to 9.99, to the place of the sigma's second digit (these read
  // "45.0e+06", "207.7e-07" and "48.0e-05" in the sigma's).
  Expect(4.5e7, 2.5e6, "4.50e+07", "0.25e+07");
  Expect(2.0771e-5, 1.23e-7, "2.077e-05", "0.012e-05");  // a thermal fit's bias_T2_deg_h_per_C2
  Expect(-2.0771e-5, 1.23e-7, "-2.077e-05", "0.012e-05");
  Expect(4.8037e-4, 1.21e-5, "4.80e-04", "0.12e-04");    // g_sensitivity_deg_s_per_g
  Expect(9.99996e-5, 1.2e-8, "1.00000e-04", "0.00012e-04");  // 9.99996 rounds to 10.0000: the next power
  Expect(4.0e-4, 9.96e-5, "4.0e-04", "1.0e-04");         // the sigma carries to 1.0e-04
  Expect(9.6e-4, 9.96e-4, "1.0e-03", "1.0e-03");         // both carry
}

TEST(Rounding, WithoutSigmaSixSignificantDigits) {
  Expect(0.10000000000000142, std::nullopt, "0.1", "");
  Expect(10.100000000000218, 0.0, "10.1", "");
  EXPECT_EQ(ValueWithSigma(5.387229, 0.559), "5.39 +/- 0.56");
  EXPECT_EQ(ValueWithSigma(5.387229, std::nullopt), "5.38723");
  EXPECT_EQ(UpperBoundText(2.18103), "2.2");  // up, so it still bounds
  EXPECT_EQ(UpperBoundText(0.0123), "0.013");
  EXPECT_EQ(UpperBoundText(0.02), "0.020");
  EXPECT_EQ(UpperBoundText(987), "990");
  EXPECT_EQ(UpperBoundText(0), "0");
}

}  // namespace
}  // namespace gyrocal
