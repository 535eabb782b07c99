// rounding.h: a value as a customer reads it: rounded to its uncertainty,
// the one rule of every table gyrocal prints (sheet, console, acceptance).
#pragma once

#include <optional>
#include <string>

namespace gyrocal {

struct Rounded {
  std::string value, sigma;  // sigma empty without one
};

// The sigma to two significant digits and the value to the same decimal
// place: 5.387229 +/- 0.559 -> "5.39", "0.56"; 2000.04 +/- 3.7 -> "2000.0",
// "3.7"; 12345 +/- 1234 -> "12300", "1200"; 0.99797843 +/- 0.00000301 ->
// "0.9979784", "0.0000030". Tiny or huge (value and sigma both under 1e-3,
// either from 1e6 on, or more than 10 decimals), both in the power of ten
// of the larger, to the same place: 1.23e-8 +/- 5.03e-8 -> "1.2e-08",
// "5.0e-08"; 2.0771e-5 +/- 1.23e-7 -> "2.077e-05", "0.012e-05" (as
// (2.077 +/- 0.012) x 10^-5). Without a sigma (or a zero one), the value to
// six significant digits.
Rounded RoundToSigma(double value, std::optional<double> sigma);

// An upper bound to two significant digits, rounded up (so it still bounds):
// 2.18103 -> "2.2", 0.0123 -> "0.013", 0 -> "0".
std::string UpperBoundText(double bound);

// Which way a scale-factor error eps_K goes, in words no reader gets
// backwards: "IEEE 952: S = S0 (1 + eps_K), input per output; the output is
// 349.9 ppm above nominal". The output per input is 1 / (1 + 1e-6 eps_K)
// of nominal.
std::string ScaleFactorErrorWords(double eps_K_ppm, std::optional<double> sigma_ppm);

// "value +/- sigma" (or the value alone) as one string.
std::string ValueWithSigma(double value, std::optional<double> sigma, const char* plus_minus = "+/-");

}  // namespace gyrocal
