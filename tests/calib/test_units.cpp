#include "calib/time_checks.h"
#include "calib/units.h"

#include <gtest/gtest.h>

namespace gyrocal::units {

TEST(Units, EarthRateMatchesDesign) {
  // DESIGN §1: Omega_E = 7.2921150e-5 rad/s = 15.041067 deg/h.
  EXPECT_NEAR(kEarthRate_deg_h, 15.041067, 5e-7);
}

TEST(Units, AngleRandomWalkBridge) {
  // N[deg/h/sqrt(Hz)] = 60 N[deg/sqrt(h)]; 0.6 deg/sqrt(h) = 1.745e-4 rad/s/sqrt(Hz).
  EXPECT_DOUBLE_EQ(ArwDegRtHToDegHRtHz(0.6), 36.0);
  EXPECT_NEAR(ArwDegRtHToRadSRtHz(0.6), 1.7453292519943e-4, 1e-16);
  EXPECT_NEAR(ArwRadSRtHzToDegRtH(1.7453292519943e-4), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(ArwDegHRtHzToDegRtH(36.0), 0.6);
  // White-noise sample sigma at 100 Hz: 36 deg/h/sqrt(Hz) * sqrt(100 Hz) = 360 deg/h
  // = 0.1 deg/s, i.e. N/60 * sqrt(fs) in deg/s.
  EXPECT_NEAR(WhiteSampleSigma_deg_h(0.6, 100.0), 360.0, 1e-12);
  EXPECT_NEAR(DegHToDegS(WhiteSampleSigma_deg_h(0.6, 100.0)), 0.6 / 60.0 * 10.0, 1e-15);
}

TEST(Units, RatesAndAngles) {
  EXPECT_DOUBLE_EQ(DegSToDegH(1.0), 3600.0);
  EXPECT_NEAR(RadSToDegH(1.0), 206264.80624709636, 1e-8);
  EXPECT_DOUBLE_EQ(MradToRad(5.0), 0.005);
  EXPECT_DOUBLE_EQ(ArcsecToDeg(3600.0), 1.0);
  // Rate random walk: 1 deg/h/sqrt(h) = 1/60 deg/h/sqrt(s).
  EXPECT_DOUBLE_EQ(RrwDegHRtHToDegHRtS(60.0), 1.0);
  // Rate ramp: 3600 deg/h^2 = 1 deg/h per second.
  EXPECT_DOUBLE_EQ(RampDegH2ToDegHPerS(3600.0), 1.0);
}

}  // namespace gyrocal::units

namespace gyrocal {
namespace {

TEST(IsoDate, RealDaysAndTimesOnly) {
  for (const char* ok : {"2026-12-14", "2024-02-29", "2000-02-29", "2026-12-14T09:30", "2026-12-14T09:30:00",
                         "2026-12-14T09:30:00Z", "2026-12-14T23:59:60+01:00", "2026-12-14T09:30-05:00"})
    EXPECT_TRUE(IsIsoDate(ok)) << ok;
  for (const char* bad : {"", "2026", "2026-1-14", "2026-13-01", "2026-00-10", "2026-02-29", "1900-02-29",
                          "2026-04-31", "2026-12-14 09:30", "2026-12-14T24:00", "2026-12-14T09:61",
                          "2026-12-14T09:30:00ZZ", "2026-12-14T09:30+0100", "12/14/2026", "2026-12-14x"})
    EXPECT_FALSE(IsIsoDate(bad)) << bad;
}

}  // namespace
}  // namespace gyrocal
