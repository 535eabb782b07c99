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

TEST(Rounding, FarFromOneInTheSigmasPowerOfTen) {
  Expect(1.23e-8, 5.03e-8, "1.2e-08", "5.0e-08");  // was "+/- 5.03e-" / "08" on the sheet
  Expect(-3.0e-10, 5.0e-8, "0.0e-08", "5.0e-08");
  Expect(4.5e7, 2.5e6, "45.0e+06", "2.5e+06");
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
