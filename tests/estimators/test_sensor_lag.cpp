// The lag measured from two temperature columns (estimators/sensor_lag.h):
// bins made by hand from the chamber plan's setpoints and the filter's
// exact response, so the truth is known to rounding. Exact recovery without
// noise, the swapped columns flagged, no false flag on a gyro without lag,
// and the sigma against the scatter over seeds with white and with
// correlated (AR(1)) residuals, where the white formula would be 4 times
// too small.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "calib/observations.h"
#include "calib/rng.h"
#include "calib/thermal_lag.h"
#include "estimators/sensor_lag.h"
#include "io/plan_io.h"

namespace gyrocal {
namespace {

const std::string kSource = GYROCAL_SOURCE_DIR;

// The chamber plan's bins (60 s, every station cut), the chamber's line the
// plan's setpoints, the sensor's mean the chamber lagged by lag_s, offset by
// offset_C, plus noise[i] on bin i.
const std::vector<Bin>& ChamberBins() {
  static const std::vector<Bin> bins = [] {
    Plan plan = ReadPlan(kSource + "/testplans/thermal_chamber.yaml");
    plan.temperature_source = TemperatureSource::kSensor;
    ObservationOptions cut;
    cut.temp_constant_C = 0.0;
    return PredictedBins(plan, cut);
  }();
  return bins;
}

std::vector<Bin> TwoColumnBins(double lag_s, double offset_C, const std::vector<double>& noise = {}) {
  std::vector<Bin> bins = ChamberBins();
  const std::vector<Bin> gyro = LaggedBins(bins, lag_s);
  for (size_t i = 0; i < bins.size(); ++i) {
    bins[i].chamber_mean_C = bins[i].temp_mean_C;
    bins[i].chamber_dTdt_C_per_min = bins[i].dTdt_C_per_min;
    bins[i].temp_mean_C = gyro[i].temp_mean_C + offset_C + (noise.empty() ? 0.0 : noise[i]);
    bins[i].dTdt_C_per_min = gyro[i].dTdt_C_per_min;
    bins[i].temp_spread_C = gyro[i].temp_spread_C;
  }
  return bins;
}

std::vector<double> WhiteNoise(size_t n, double sigma_C, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (double& v : x) v = sigma_C * rng.Normal();
  return x;
}

// AR(1) with lag-1 correlation rho and marginal sigma, started stationary.
std::vector<double> Ar1Noise(size_t n, double sigma_C, double rho, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  const double innovation = sigma_C * std::sqrt(1 - rho * rho);
  x[0] = sigma_C * rng.Normal();
  for (size_t i = 1; i < n; ++i) x[i] = rho * x[i - 1] + innovation * rng.Normal();
  return x;
}

TEST(SensorLag, NoiselessBinsGiveTheLagAndOffsetExactly) {
  const SensorLag m = MeasureSensorLag(TwoColumnBins(480.0, 0.7));
  ASSERT_TRUE(m.forward.determined);
  EXPECT_NEAR(m.forward.lag_s, 480.0, 1e-4);
  EXPECT_NEAR(m.forward.offset_C, 0.7, 1e-9);
  EXPECT_LT(m.forward.residual_rms_C, 1e-9);
  EXPECT_EQ(m.forward.bins, 300);
  EXPECT_FALSE(m.chamber_lags_sensor);
  // The chamber cannot be the sensor's lag: the reverse fit sits at no lag.
  EXPECT_LT(m.reverse.lag_s, 1.0);
}

TEST(SensorLag, SwappedColumnsAreFlagged) {
  std::vector<Bin> bins = TwoColumnBins(480.0, 0.0, WhiteNoise(300, 1e-3, 7));
  for (Bin& b : bins) {
    std::swap(b.temp_mean_C, b.chamber_mean_C);
    std::swap(b.dTdt_C_per_min, b.chamber_dTdt_C_per_min);
  }
  const SensorLag m = MeasureSensorLag(bins);
  EXPECT_TRUE(m.chamber_lags_sensor);
  EXPECT_NEAR(m.reverse.lag_s, 480.0, 5 * m.reverse.sigma_s);
  EXPECT_LT(m.forward.lag_s, 1.0);
  const std::string text = ChamberLagsSensorMessage(m);
  EXPECT_NE(text.find("temp_chamber_C does not lead temp_C"), std::string::npos) << text;
  EXPECT_NE(text.find("swapped"), std::string::npos) << text;
}

// A gyro that follows the chamber at once (lag 0), white residuals: the
// reverse fit's lag never reaches five sigma in 200 seeds (its largest
// was 4.1 sigma, a tail heavier than the normal's at the boundary: at 3.29
// sigma 1 of the 200 fired).
TEST(SensorLag, NoLagIsNotTakenForASwap) {
  int fired = 0;
  double largest_z = 0;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    const SensorLag m = MeasureSensorLag(TwoColumnBins(0.0, 0.0, WhiteNoise(300, 1e-3, seed)));
    fired += m.chamber_lags_sensor;
    largest_z = std::max(largest_z, m.reverse.lag_s / m.reverse.sigma_s);
  }
  std::printf("no lag: the reverse fit's largest z %.2f\n", largest_z);
  EXPECT_EQ(fired, 0);
}

struct Coverage {
  double rms_z = 0, rms_z_white = 0, rms_z_newey_west = 0;
};
template <typename Noise>
Coverage CoverageOverSeeds(int seeds, Noise noise) {
  double z2 = 0, z2_white = 0, z2_nw = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const SensorLag m = MeasureSensorLag(TwoColumnBins(480.0, 0.3, noise(seed)));
    EXPECT_TRUE(m.forward.determined && !m.chamber_lags_sensor);
    const double e = m.forward.lag_s - 480.0;
    z2 += e * e / (m.forward.sigma_s * m.forward.sigma_s) / seeds;
    z2_white += e * e / (m.forward.white_sigma_s * m.forward.white_sigma_s) / seeds;
    z2_nw += e * e / (m.forward.newey_west_sigma_s * m.forward.newey_west_sigma_s) / seeds;
  }
  return {std::sqrt(z2), std::sqrt(z2_white), std::sqrt(z2_nw)};
}

// White residuals (2e-3 degC a bin): rms z near 1 (its standard error over
// 200 seeds is about 0.05).
TEST(SensorLag, SigmaMatchesTheScatterWithWhiteResiduals) {
  const Coverage c = CoverageOverSeeds(200, [](int seed) { return WhiteNoise(300, 2e-3, 1000 + seed); });
  std::printf("white residuals: rms z %.3f (white formula %.3f, Newey-West %.3f)\n", c.rms_z, c.rms_z_white,
              c.rms_z_newey_west);
  EXPECT_GT(c.rms_z, 0.85);
  EXPECT_LT(c.rms_z, 1.15);
}

// Residuals correlated over about ten bins (AR(1), rho 0.9 a bin, as a
// chamber's slow control cycle): the white formula's sigma is sqrt(19)
// times too small; the sandwich's stays near the scatter.
TEST(SensorLag, SigmaMatchesTheScatterWithCorrelatedResiduals) {
  const Coverage c = CoverageOverSeeds(200, [](int seed) { return Ar1Noise(300, 2e-3, 0.9, 5000 + seed); });
  std::printf("AR(1) residuals, rho 0.9: rms z %.3f (white formula %.3f, Newey-West %.3f)\n", c.rms_z,
              c.rms_z_white, c.rms_z_newey_west);
  EXPECT_GT(c.rms_z, 0.85);
  EXPECT_LT(c.rms_z, 1.2);
  EXPECT_GT(c.rms_z_white, 2.0);
}

// The same readings in both columns (no lag, no noise): no lag told, no
// bound (the difference has no noise to scale one by), and never a swap.
TEST(SensorLag, IdenticalColumnsAreTheSameReadings) {
  const SensorLag m = MeasureSensorLag(TwoColumnBins(0.0, 0.25));
  EXPECT_TRUE(m.forward.same_readings);
  EXPECT_FALSE(m.forward.shown || m.forward.bounded());
  EXPECT_FALSE(m.chamber_lags_sensor);
  // A real lag without noise is no such thing: it shows.
  const SensorLag lagged = MeasureSensorLag(TwoColumnBins(30.0, 0.25));
  EXPECT_FALSE(lagged.forward.same_readings);
  EXPECT_TRUE(lagged.forward.shown);
}

// No lag, white residuals of 2e-3 degC a bin, 60 seeds: the lag shows in
// at most 2 (the test's false alarm is 1% of the half that leaves the
// boundary 0: 0.5%), and each other seed is bounded above the truth. A
// true lag of one sigma: the bound at k = 2 or the measured value's 2
// sigma covers it in at least 56 of 60 (98% expected).
TEST(SensorLag, ALagThatDoesNotShowIsBoundedAndTheBoundCovers) {
  int shown = 0;
  double sigma = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const LagFitOfColumns f = MeasureSensorLag(TwoColumnBins(0.0, 0.0, WhiteNoise(300, 2e-3, 7000 + seed))).forward;
    shown += f.shown;
    if (!f.shown) {
      ASSERT_TRUE(f.bounded());
      EXPECT_GT(f.upper_bound_k2_s, f.upper_bound_s);
      EXPECT_DOUBLE_EQ(f.upper_bound_k2_s - f.upper_bound_s, f.sigma_s);
    }
    sigma += f.sigma_s / 60;
  }
  int covered = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const LagFitOfColumns f =
        MeasureSensorLag(TwoColumnBins(sigma, 0.0, WhiteNoise(300, 2e-3, 8000 + seed))).forward;
    covered += f.shown ? std::abs(f.lag_s - sigma) < 2 * f.sigma_s : f.upper_bound_k2_s >= sigma;
  }
  std::printf("no lag: shown in %d of 60 (sigma %.4f s); a lag of one sigma covered in %d of 60\n", shown, sigma,
              covered);
  EXPECT_LE(shown, 2);
  EXPECT_GE(covered, 56);
}

}  // namespace
}  // namespace gyrocal
