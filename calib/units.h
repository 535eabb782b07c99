// units.h: every unit conversion gyrocal does, in one place.
//
// Names carry their units (rate_deg_h, theta_x_rad, tau_s). Files use degrees
// and hours; the forward model works in deg/h because the IEEE 952 equation
// (and so every spec value) is written in deg/h.
#pragma once

#include <cmath>

namespace gyrocal::units {

inline constexpr double kPi = 3.14159265358979323846;

// Earth rotation rate (WGS-84), rad/s and deg/h.
inline constexpr double kEarthRate_rad_s = 7.2921150e-5;
inline constexpr double kEarthRate_deg_h = kEarthRate_rad_s * 180.0 / kPi * 3600.0;

inline constexpr double kSecondsPerHour = 3600.0;
// One deg/h in rad/s, for the loops that convert sample by sample.
inline constexpr double kRadSPerDegH = kPi / 180.0 / kSecondsPerHour;
inline constexpr double kSecondsPerMinute = 60.0;
inline constexpr double kArcsecPerDeg = 3600.0;

// Angles.
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }
constexpr double MradToRad(double mrad) { return mrad * 1e-3; }
constexpr double RadToMrad(double rad) { return rad * 1e3; }
constexpr double ArcsecToDeg(double arcsec) { return arcsec / kArcsecPerDeg; }
constexpr double DegToArcsec(double deg) { return deg * kArcsecPerDeg; }

// Rates.
constexpr double DegSToDegH(double rate_deg_s) { return rate_deg_s * kSecondsPerHour; }
constexpr double DegHToDegS(double rate_deg_h) { return rate_deg_h / kSecondsPerHour; }
constexpr double RadSToDegH(double rate_rad_s) { return DegSToDegH(RadToDeg(rate_rad_s)); }
constexpr double DegHToRadS(double rate_deg_h) { return DegToRad(DegHToDegS(rate_deg_h)); }

// Temperature rate: the model's dT/dt is in degC/min.
constexpr double CPerSToCPerMin(double c_per_s) { return c_per_s * kSecondsPerMinute; }
constexpr double CPerMinToCPerS(double c_per_min) { return c_per_min / kSecondsPerMinute; }

// Angle random walk bridge (DESIGN §3):
//   N[deg/h/sqrt(Hz)] = 60 * N[deg/sqrt(h)]   (sqrt(3600 s/h) = 60)
//   N[rad/s/sqrt(Hz)] = N[deg/h/sqrt(Hz)] * (pi/180) / 3600
constexpr double ArwDegRtHToDegHRtHz(double n_deg_rt_h) { return 60.0 * n_deg_rt_h; }
constexpr double ArwDegHRtHzToDegRtH(double n_deg_h_rt_hz) { return n_deg_h_rt_hz / 60.0; }
constexpr double ArwDegRtHToRadSRtHz(double n_deg_rt_h) {
  return DegHToRadS(ArwDegRtHToDegHRtHz(n_deg_rt_h));
}
constexpr double ArwRadSRtHzToDegRtH(double n_rad_s_rt_hz) {
  return ArwDegHRtHzToDegRtH(RadSToDegH(n_rad_s_rt_hz));
}
// One-sample sigma of white rate noise N sampled at fs: N / sqrt(dt).
inline double WhiteSampleSigma_deg_h(double n_deg_rt_h, double sample_rate_hz) {
  return ArwDegRtHToDegHRtHz(n_deg_rt_h) * std::sqrt(sample_rate_hz);
}

// Rate random walk K: K[deg/h/sqrt(h)] -> deg/h per sqrt(s) is K / 60.
constexpr double RrwDegHRtHToDegHRtS(double k_deg_h_rt_h) { return k_deg_h_rt_h / 60.0; }
// Kalibr's gyroscope_random_walk, rad/s^2/sqrt(Hz) = rad/s per sqrt(s).
constexpr double RrwDegHRtHToRadS2RtHz(double k_deg_h_rt_h) {
  return DegHToRadS(RrwDegHRtHToDegHRtS(k_deg_h_rt_h));
}

// Rate ramp R: deg/h^2 -> deg/h per second.
constexpr double RampDegH2ToDegHPerS(double r_deg_h2) { return r_deg_h2 / kSecondsPerHour; }

// A scale-factor error in ppm as the factor it makes: the model's output is
// the input over 1 + 1e-6 eps_K (templated for Ceres' Jets).
template <typename T>
constexpr T OnePlusPpm(const T& ppm) {
  return 1.0 + 1e-6 * ppm;
}

}  // namespace gyrocal::units
