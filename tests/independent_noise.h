// independent_noise.h: noise generators written apart from calib/noise, so
// that tests and benchmarks of the estimators do not only see the noise the
// product's own simulator makes.
//
// Flicker (bias instability) by the method of Timmer and Koenig (1995): a
// Gaussian random Fourier amplitude per frequency with the power spectral
// density of IEEE 952 Annex C, S(f) = B^2 / (2 pi f), then one inverse FFT.
// Annex C's S is two-sided (sigma^2(tau) = 4 int S sin^4(pi f tau) / (pi f
// tau)^2 df over f > 0), so the one-sided density drawn here is 2 S. The record is twice the run (so its periodic wrap does not
// correlate the ends), and its lowest frequency 1 / (2 T) is the only cut-off
// the spectrum has. The Allan deviation of the result is flat at 0.664 B.
#pragma once

#include <unsupported/Eigen/FFT>

#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "calib/simulate.h"
#include "estimators/campaign.h"

namespace gyrocal::testing {

// samples of flicker noise, deg/h, at sample_rate_hz.
inline std::vector<double> FlickerNoise_deg_h(double B_deg_h, int64_t samples, double sample_rate_hz,
                                              uint64_t seed) {
  int64_t n = 1;
  while (n < 2 * samples) n *= 2;
  const double df = sample_rate_hz / static_cast<double>(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<std::complex<double>> spectrum(static_cast<size_t>(n));
  for (int64_t k = 1; k <= n / 2; ++k) {
    const double f = k * df;
    const double amplitude = std::sqrt(2 * B_deg_h * B_deg_h / (2 * M_PI * f) * df);
    // x_m = sum_k amplitude (a cos + b sin)(2 pi k m / n): each k adds S(f_k) df to the variance.
    spectrum[static_cast<size_t>(k)] = amplitude * std::complex<double>(normal(rng), -normal(rng));
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> x;
  fft.inv(x, spectrum);  // (1/n) sum_k X_k e^{+2 pi i k m / n}
  std::vector<double> out(static_cast<size_t>(samples));
  for (int64_t m = 0; m < samples; ++m) out[static_cast<size_t>(m)] = static_cast<double>(n) * x[static_cast<size_t>(m)].real();
  return out;
}

// The noises of the honesty checks, on a truth's noise section: white (N
// 0.05 deg/sqrt(h)); white N 0.01 plus a Gauss-Markov term (0.05 deg/h,
// T_c 300 s); white N 0.01 plus flicker B 0.05 deg/h (crossing near 330 s);
// rw: white N 0.01 plus a random walk K 0.1 deg/h/sqrt(h) (crossing near
// 620 s).
inline void SetHonestyNoise(const std::string& kind, Spec* truth) {
  for (auto& e : truth->noise) e.value = 0;
  truth->noise[kN_deg_rt_h].value = kind == "white" ? 0.05 : 0.01;
  if (kind == "markov") {
    truth->noise[kMarkovSigma_deg_h].value = 0.05;
    truth->noise[kMarkovTau_s].value = 300;
  }
  if (kind == "flicker" || kind == "flicker-sim") truth->noise[kB_deg_h].value = 0.05;
  if (kind == "rw") truth->noise[kK_deg_h_rt_h].value = 0.1;
}

// One simulated run of plan from truth, fitted as a campaign. With
// independent_flicker, the truth's B is drawn by FlickerNoise_deg_h (seeded
// from seed) instead of the simulator's own processes.
inline CampaignFit SimulateAndFitCampaign(const Spec& truth, const Plan& plan, uint64_t seed, const Spec* nominal,
                                          bool independent_flicker) {
  SimulateOptions sim;
  sim.seed = seed;
  Spec simulated = truth;
  std::vector<double> flicker;
  if (independent_flicker && truth.noise[kB_deg_h].value > 0) {
    simulated.noise[kB_deg_h].value = 0;
    flicker = FlickerNoise_deg_h(truth.noise[kB_deg_h].value, plan.TotalSamples(), plan.sample_rate_hz, seed + 1000003);
    sim.added_drift_deg_h = [&flicker](int64_t i) { return flicker[static_cast<size_t>(i)]; };
  }
  std::vector<Observations> runs;
  runs.push_back(SimulateObservations(simulated, plan, sim, ObservationOptions{}));
  CampaignInputs in;
  in.plan = &plan;
  in.nominal = nominal;
  return FitCampaign(in, std::move(runs));
}

}  // namespace gyrocal::testing
