#include "report/rounding.h"

#include "calib/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace gyrocal {

namespace {

std::string Fixed(double x, int decimals) {
  char b[64];
  if (decimals >= 0) {
    std::snprintf(b, sizeof b, "%.*f", decimals, x);
  } else {
    const double unit = std::pow(10.0, -decimals);
    std::snprintf(b, sizeof b, "%.0f", std::round(x / unit) * unit);
  }
  std::string s = b;
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s.erase(0, s[0] == '-');  // no "-0.00"
  return s;
}

// x in units of 10^exponent, the mantissa to `decimals` places.
std::string Scientific(double x, int exponent, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*fe%+03d", decimals, x / std::pow(10.0, exponent), exponent);
  std::string s = b;
  if (s[0] == '-' && std::strtod(s.c_str() + 1, nullptr) == 0.0) s.erase(0, 1);
  return s;
}

// Value and sigma in one power of ten, the larger one's, so that its
// mantissa reads 1 to 9.99 (2.077e-05, never 207.7e-07), both to the place
// of the sigma's second digit, 10^(sigma_exponent - 1).
Rounded SharedScientific(double value, double sigma, int sigma_exponent) {
  const int place = sigma_exponent - 1;
  const double size = std::max(std::abs(value), sigma);
  int exponent = static_cast<int>(std::floor(std::log10(size)));
  // 9.996e-05 to the place 1e-07 rounds to 10.00e-05: the next power.
  if (std::round(size / std::pow(10.0, place)) >= 10 * std::pow(10.0, exponent - place)) ++exponent;
  exponent = std::max(exponent, sigma_exponent);  // a sigma that rounds up a power (0.0996 -> 0.10)
  return {Scientific(value, exponent, exponent - place), Scientific(sigma, exponent, exponent - place)};
}

}  // namespace

Rounded RoundToSigma(double value, std::optional<double> sigma) {
  Rounded r;
  if (!sigma || !(*sigma > 0) || !std::isfinite(*sigma)) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", value);
    r.value = b;
    return r;
  }
  int e = static_cast<int>(std::floor(std::log10(*sigma)));
  if (std::round(*sigma / std::pow(10.0, e - 1)) >= 100) ++e;  // 0.0996 rounds to 0.10
  // Fixed decimals read best while the numbers are of everyday size (a
  // scale factor 0.9979784 +/- 0.0000030); tiny or huge ones take the
  // sigma's power of ten.
  const double size = std::max(std::abs(value), *sigma);
  if (1 - e > 10 || size < 1e-3 || size >= 1e6) return SharedScientific(value, *sigma, e);
  const int decimals = 1 - e;
  r.sigma = Fixed(*sigma, decimals);
  r.value = Fixed(value, decimals);
  return r;
}

std::string UpperBoundText(double bound) {
  if (!(bound > 0) || !std::isfinite(bound)) return RoundToSigma(bound, std::nullopt).value;
  const int e = static_cast<int>(std::floor(std::log10(bound)));
  const double unit = std::pow(10.0, e - 1);
  // The least multiple of the unit not below the bound (a hair of slack for
  // a bound that is already round, like 0.02).
  const double up = std::ceil(bound / unit * (1 - 1e-12)) * unit;
  return RoundToSigma(up, 10 * unit).value;  // a sigma of 10^e: two significant digits
}

std::string ValueWithSigma(double value, std::optional<double> sigma, const char* plus_minus) {
  const Rounded r = RoundToSigma(value, sigma);
  return r.sigma.empty() ? r.value : r.value + " " + plus_minus + " " + r.sigma;
}

std::string ScaleFactorErrorWords(double eps_K_ppm, std::optional<double> sigma_ppm) {
  const double output_ppm = 1e6 * (1.0 / units::OnePlusPpm(eps_K_ppm) - 1.0);
  const std::string size = RoundToSigma(std::abs(output_ppm), sigma_ppm).value;
  return "IEEE 952: S = S0 (1 + eps_K), input per output; the output is " + size + " ppm " +
         (output_ppm >= 0 ? "above" : "below") + " nominal";
}

}  // namespace gyrocal
