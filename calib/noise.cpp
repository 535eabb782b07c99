#include "calib/noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "calib/units.h"

namespace gyrocal {

void RandomDrift::AddMarkov(double sigma_deg_h, double tau_c_s, double dt_s) {
  if (num_markov_ >= kMaxMarkov) throw std::runtime_error("too many Markov processes");
  Markov& m = markov_[num_markov_++];
  int64_t step = 1;
  while (2 * step * dt_s <= tau_c_s / 100.0 && step < (int64_t{1} << 30)) step *= 2;
  if (step < 8) step = 1;  // interpolation pays only for a few samples per knot
  const double h = step * dt_s;
  m.phi = std::exp(-h / tau_c_s);
  m.q = sigma_deg_h * std::sqrt(-std::expm1(-2.0 * h / tau_c_s));
  m.x = sigma_deg_h * rng_.Normal();  // stationary start
  m.mask = step - 1;
  m.next = m.x;  // the first call moves to the first knot (k = 0)
}

RandomDrift::RandomDrift(const NoiseTerms& t, double fs, double b_tau_lo_s, double b_tau_hi_s,
                         uint64_t seed)
    : rng_(seed) {
  const double dt = 1.0 / fs;
  white_sigma_ = units::WhiteSampleSigma_deg_h(t[kN_deg_rt_h], fs);
  rrw_step_ = units::RrwDegHRtHToDegHRtS(t[kK_deg_h_rt_h]) * std::sqrt(dt);
  ramp_step_ = units::RampDegH2ToDegHPerS(t[kR_deg_h2]) * dt;
  if (t[kMarkovSigma_deg_h] > 0) AddMarkov(t[kMarkovSigma_deg_h], t[kMarkovTau_s], dt);
  if (t[kB_deg_h] > 0) {
    const MarkovSum b = BiasInstabilityProcesses(t[kB_deg_h], std::max(b_tau_lo_s, 2.0 * dt), b_tau_hi_s);
    b_tau_c_s_ = b.tau_c_s;
    b_sigma_deg_h_ = b.sigma_deg_h;
    for (double tc : b_tau_c_s_) AddMarkov(b_sigma_deg_h_, tc, dt);
  }
}

std::array<double, 2> FlickerRange_s(double span_s) {
  const double hi = BiasInstabilityTauHi_s(span_s);
  // The lower end moved down to a whole number of decades below hi, so the
  // slowest process follows the span smoothly.
  const double decades = std::ceil(std::log10(hi / kBiasInstabilityTauLo_s) - 1e-9);
  return {hi / std::pow(10.0, decades), hi};
}

MarkovSum FlickerOverRun(double B_deg_h, double span_s) {
  const std::array<double, 2> range = FlickerRange_s(span_s);
  return BiasInstabilityProcesses(B_deg_h, range[0], range[1]);
}

double MarkovSum::Avar_deg_h2(double tau_s) const {
  double a = 0.0;
  for (double tc : tau_c_s) a += MarkovAvar(sigma_deg_h, tc, tau_s);
  return a;
}

MarkovSum BiasInstabilityProcesses(double B_deg_h, double lo, double hi) {
  MarkovSum b;
  hi = std::max(hi, 10.0 * lo);
  // Peak of a Markov Allan deviation is at tau = 1.89 T_c: one process per
  // decade so the peaks cover [lo, hi], plus one decade either side.
  const int n = static_cast<int>(std::ceil(std::log10(hi / lo))) + 3;
  for (int j = 0; j < n; ++j) b.tau_c_s.push_back(lo / kMarkovAllanPeakTauOverTc * std::pow(10.0, j - 1));
  // Mean Allan variance over the range per unit process variance.
  double mean = 0.0;
  const int kGrid = 200;
  for (int g = 0; g <= kGrid; ++g) {
    const double tau = lo * std::pow(hi / lo, static_cast<double>(g) / kGrid);
    for (double tc : b.tau_c_s) mean += MarkovAvar(1.0, tc, tau);
  }
  mean /= (kGrid + 1);
  const double target = 2.0 * std::log(2.0) / units::kPi * B_deg_h * B_deg_h;
  b.sigma_deg_h = std::sqrt(target / mean);
  return b;
}

double RandomDrift::BiasInstabilityAvar(double tau_s) const {
  return MarkovSum{b_sigma_deg_h_, b_tau_c_s_}.Avar_deg_h2(tau_s);
}

double TermAvar_deg_h2(const NoiseTerms& t, NoiseIndex term, double tau_s) {
  if (term < kPowerLawTerms) {
    const double v = t[term];
    const double c = AvarCoefficient(term, v);
    switch (AvarTauPower(term)) {
      case -2: return c / (tau_s * tau_s);
      case -1: return c / tau_s;
      case 0: return c;
      case 1: return c * tau_s;
      default: return c * tau_s * tau_s;
    }
  }
  if (term == kMarkovSigma_deg_h && t[kMarkovSigma_deg_h] > 0 && t[kMarkovTau_s] > 0)
    return MarkovAvar(t[kMarkovSigma_deg_h], t[kMarkovTau_s], tau_s);
  return 0.0;
}

double NoiseAvar_deg_h2(const NoiseTerms& t, double tau_s) {
  double sum = 0.0;
  for (int k = 0; k <= kMarkovSigma_deg_h; ++k) sum += TermAvar_deg_h2(t, static_cast<NoiseIndex>(k), tau_s);
  return sum;
}

}  // namespace gyrocal
