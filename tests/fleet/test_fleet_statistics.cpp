// The fleet's statistics against closed forms and hand-computed cases.
#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>

#include "calib/rng.h"
#include "fleet/spec_record.h"
#include "fleet/statistics.h"

namespace gyrocal::fleet {
namespace {

TEST(FleetStatistics, CapabilityAndBissellIntervalByHand) {
  // x = 1..5: mean 3, sd sqrt(2.5); limits [-7, 11].
  const std::vector<double> x{1, 2, 3, 4, 5};
  const Capability c = CapabilityOf(x, -7, 11);
  const double sd = std::sqrt(2.5);
  EXPECT_EQ(c.n, 5);
  EXPECT_DOUBLE_EQ(c.mean, 3);
  EXPECT_DOUBLE_EQ(c.sd, sd);
  EXPECT_DOUBLE_EQ(*c.cp, 18 / (6 * sd));
  const double cpk = 8 / (3 * sd);  // USL side: 11 - 3 = 8 (LSL side 10)
  EXPECT_DOUBLE_EQ(*c.cpk, cpk);
  const double half = 1.959963984540054 * std::sqrt(1.0 / 45 + cpk * cpk / 8);
  EXPECT_NEAR((*c.cpk_ci95)[0], cpk - half, 1e-12);
  EXPECT_NEAR((*c.cpk_ci95)[1], cpk + half, 1e-12);
}

TEST(FleetStatistics, OneSidedLimitHasCpkButNoCp) {
  const Capability c = CapabilityOf({1, 2, 3, 4, 5}, -INFINITY, 6);
  EXPECT_FALSE(c.cp);
  EXPECT_DOUBLE_EQ(*c.cpk, 3 / (3 * std::sqrt(2.5)));
  EXPECT_FALSE(CapabilityOf({2, 2, 2}, -1, 3).cpk);  // sd 0: no capability index
}

TEST(FleetStatistics, OutlierIsJudgedAgainstTheOthers) {
  // Eleven values 0 +/- 1 and one at 10: counted with itself it lies only
  // (n-1)/sqrt(n) = 3.2 sd out; against the others, far beyond 4 sd.
  std::vector<double> x{-1, 1, -1, 1, -1, 1, -1, 1, -1, 1, 0, 10};
  const auto out = Outliers(x);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], 11u);
  x.back() = 3;  // 3 / 0.95 = 3.1 sd from the others: not an outlier
  EXPECT_TRUE(Outliers(x).empty());
}

TEST(FleetStatistics, DriftLineAndItsSigmaInClosedForm) {
  // Values 1, 2, 3 at 0, 1, 2 years (365.25 days apart), sigma 0.1 each:
  // slope 1 per year, var = s^2 / sum (t - tbar)^2 = 0.01 / 2.
  const std::vector<DriftPoint> p{{0, 1.0, 0.1}, {365, 2.0, 0.1}, {730, 3.0, 0.1}};
  const auto d = FitDrift(p);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->rate_per_year, 365.25 / 365, 1e-9);
  EXPECT_NEAR(d->rate_sigma_per_year, 0.1 / std::sqrt(2.0) * 365.25 / 365, 1e-9);
  EXPECT_EQ(d->dof, 1);
  EXPECT_NEAR(d->chi2, 0, 1e-18);
  EXPECT_DOUBLE_EQ(d->scale, 1);
  // The value at the last date: var(a + b t) at t = tmax, s^2 (1/3 + 1/2).
  EXPECT_NEAR(d->value_sigma_at_last, 0.1 * std::sqrt(1.0 / 3 + 1.0 / 2), 1e-9);
  EXPECT_FALSE(FitDrift({{0, 1.0, 0.1}, {0, 2.0, 0.1}}));  // one date: no line
}

TEST(FleetStatistics, ScatterBeyondTheSigmasInflatesThem) {
  const std::vector<DriftPoint> p{{0, 0.0, 0.1}, {365, 2.0, 0.1}, {730, 2.0, 0.1}};
  const auto d = FitDrift(p);
  ASSERT_TRUE(d);
  // Residuals of the line v = 1/3 + t (per 365 days): -1/3, 2/3, -1/3 over 0.1.
  EXPECT_NEAR(d->chi2, (1.0 / 9 + 4.0 / 9 + 1.0 / 9) / 0.01, 1e-9);
  EXPECT_NEAR(d->scale, std::sqrt(d->chi2), 1e-12);
}

TEST(FleetStatistics, RecalibrationDayWhereTheBandReachesTheLimit) {
  // 1 per 365 days from 0 at day 365, sigmas tiny: the limit just under 2
  // is reached 730 days after the last date.
  const auto d = FitDrift({{0, -1.0, 1e-9}, {365, 0.0, 1e-9}});
  ASSERT_TRUE(d);
  const auto day = RecalibrationDay(*d, -5, 2.0 - 1e-6, 2);
  ASSERT_TRUE(day);
  EXPECT_EQ(*day, 365 + 730);
  // Already at the limit: due on the last date; drifting away: none.
  EXPECT_EQ(*RecalibrationDay(*d, -5, -0.0, 2), 365);
  EXPECT_FALSE(RecalibrationDay(*d, -5, 1e6, 2));
}

TEST(FleetStatistics, VariablesPlanKByHandAndByMonteCarlo) {
  // n 12, AQL 1%, producer's risk 5%: z_p 2.326348, z_a 1.644854, the
  // smaller root of (1 - z_a^2/24) k^2 - 2 z_p k + z_p^2 - z_a^2/12 = 0.
  const double zp = 2.3263478740408408, za = 1.6448536269514722;
  const double a = 1 - za * za / 24, c = zp * zp - za * za / 12;
  const double want = (2 * zp - std::sqrt(4 * zp * zp - 4 * a * c)) / (2 * a);
  const auto k = VariablesPlanK(12, 0.01);
  ASSERT_TRUE(k);
  EXPECT_NEAR(*k, want, 1e-12);
  EXPECT_NEAR(*k, 1.607, 5e-3);
  EXPECT_NEAR(VariablesAcceptanceProbability(12, *k, 0.01), 0.95, 1e-12);
  // Lots of 12 from a process 1% beyond its USL: about 95% accepted.
  Rng rng(11);
  int accepted = 0;
  const int lots = 20000;
  for (int l = 0; l < lots; ++l) {
    std::vector<double> x(12);
    for (double& v : x) v = rng.Normal();
    const Capability cap = CapabilityOf(x, -INFINITY, zp);
    accepted += (zp - cap.mean) / cap.sd >= *k;
  }
  EXPECT_NEAR(static_cast<double>(accepted) / lots, 0.95, 0.012);
  EXPECT_FALSE(VariablesPlanK(2, 0.01));
  EXPECT_FALSE(VariablesPlanK(12, 0.0));
}

TEST(FleetStatistics, ControlChartsByHand) {
  // 1 2 3 2 1: mean 1.8, mean moving range 1, sigma 1 / 1.128.
  const auto c = ChartOf({1, 2, 3, 2, 1});
  ASSERT_TRUE(c);
  const double sigma = 1 / 1.128;
  EXPECT_DOUBLE_EQ(c->center, 1.8);
  EXPECT_DOUBLE_EQ(c->sigma, sigma);
  EXPECT_DOUBLE_EQ(c->ShewhartHi(), 1.8 + 3 * sigma);
  // z1 = 0.2 * 1 + 0.8 * 1.8; its half-width 3 sigma sqrt(0.2 / 1.8 (1 - 0.8^2)) = 0.6 sigma.
  EXPECT_DOUBLE_EQ(c->ewma[0], 0.2 + 0.8 * 1.8);
  EXPECT_NEAR(c->ewma_hi[0] - c->center, 0.6 * sigma, 1e-12);
  EXPECT_NEAR(c->ewma[1], 0.2 * 2 + 0.8 * c->ewma[0], 1e-15);
  EXPECT_TRUE(c->shewhart_outside.empty());
  // A jump: beyond 3 sigma of the moving range.
  const auto j = ChartOf({0, 0.1, 0, 0.1, 0, 5});
  ASSERT_TRUE(j);
  ASSERT_EQ(j->shewhart_outside.size(), 1u);
  EXPECT_EQ(j->shewhart_outside[0], 5u);
  EXPECT_FALSE(ChartOf({1}));
}

TEST(FleetStatistics, CusumByHand) {
  // 1 2 3 2 1: center 1.8, sigma 1 / 1.128, k = sigma / 2: C+ rises only at
  // the 3 (3 - 1.8 - k), C- at the 1s (1.8 - k - 1); nothing near h = 5 sigma.
  const auto c = ChartOf({1, 2, 3, 2, 1});
  ASSERT_TRUE(c);
  const double k = 0.5 / 1.128;
  EXPECT_DOUBLE_EQ(c->cusum_hi[1], 0.0);
  EXPECT_NEAR(c->cusum_hi[2], 3 - 1.8 - k, 1e-12);
  EXPECT_NEAR(c->cusum_hi[3], (3 - 1.8 - k) + (2 - 1.8 - k), 1e-12);
  EXPECT_NEAR(c->cusum_lo[0], 1.8 - k - 1, 1e-12);
  EXPECT_DOUBLE_EQ(c->cusum_lo[1], 0.0);
  EXPECT_TRUE(c->cusum_outside.empty());
  // A shift of 0.5 in a process that moves by 0.1: within the Shewhart
  // limits (center 0.3, sigma 1.4 / 11 / 1.128 = 0.1128), yet CUSUM
  // accumulates it: C- passes h = 0.564 at the third point (0.2436 x 2 +
  // 0.1436), C+ at the tenth (0.1436 + 0.2436 + 0.1436 + 0.2436).
  const auto s = ChartOf({0, 0.1, 0, 0.1, 0, 0.1, 0.5, 0.6, 0.5, 0.6, 0.5, 0.6});
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->sigma, 1.4 / 11 / 1.128, 1e-12);
  EXPECT_TRUE(s->shewhart_outside.empty());
  ASSERT_FALSE(s->cusum_outside.empty());
  EXPECT_EQ(s->cusum_outside.front(), 2u);
  EXPECT_NEAR(s->cusum_lo[2], 3 * (0.3 - 0.5 * s->sigma) - 0.1, 1e-12);
  EXPECT_EQ(std::count(s->cusum_outside.begin(), s->cusum_outside.end(), 8u), 0);
  EXPECT_EQ(std::count(s->cusum_outside.begin(), s->cusum_outside.end(), 9u), 1);
  EXPECT_NEAR(s->cusum_hi[9], 2 * (0.5 - 0.3 - 0.5 * s->sigma) + 2 * (0.6 - 0.3 - 0.5 * s->sigma), 1e-12);
}

TEST(FleetStatistics, EqualValuesAreNoPointOutside) {
  // 0.1 + 0.2 against 0.3: a mean off by its last bit would flag every point
  // against limits of zero width.
  const auto c = ChartOf({0.3, 0.1 + 0.2, 0.3, 0.1 + 0.2, 0.3});
  ASSERT_TRUE(c);
  EXPECT_TRUE(c->constant);
  EXPECT_TRUE(c->shewhart_outside.empty() && c->ewma_outside.empty() && c->cusum_outside.empty());
  EXPECT_FALSE(ChartOf({0.3, 0.31, 0.3})->constant);
}

TEST(FleetStatistics, EqualValuesHaveNoCapability) {
  // Six values 0.003: their sd is 4.8e-19 by rounding, which gave Cpk 1.4e15.
  const std::vector<double> x(6, 0.003);
  const Capability c = CapabilityOf(x, -INFINITY, 0.01);
  EXPECT_EQ(c.sd, 0.0);
  EXPECT_FALSE(c.cpk);
  EXPECT_TRUE(ChartOf(x)->constant);
  EXPECT_GT(CapabilityOf({0.003, 0.0030001, 0.003}, -INFINITY, 0.01).sd, 0.0);
}

TEST(FleetStatistics, IsoDates) {
  EXPECT_EQ(*DaysOfIsoDate("1970-01-01"), 0);
  EXPECT_EQ(*DaysOfIsoDate("2000-03-01"), 11017);
  EXPECT_EQ(*DaysOfIsoDate("2025-01-10T08:30:00Z"), 20098);
  EXPECT_EQ(IsoDateOfDays(20098), "2025-01-10");
  EXPECT_TRUE(DaysOfIsoDate("2024-02-29"));
  EXPECT_FALSE(DaysOfIsoDate("2023-02-29"));
  EXPECT_FALSE(DaysOfIsoDate("2025-13-01"));
  EXPECT_FALSE(DaysOfIsoDate("10 Jan 2025"));
  EXPECT_FALSE(DaysOfIsoDate("2025-01-10x"));
}

}  // namespace
}  // namespace gyrocal::fleet
