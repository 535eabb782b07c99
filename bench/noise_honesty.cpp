// Noise identification over many seeds on a MEMS-like static log: white
// noise N and flicker B (drawn by the FFT generator, tests/independent_noise.h)
// behind an 8-sample moving average and a 0.01 deg/s output step, 1e6 samples
// at 100 Hz. Prints how often each term is found and the rms of the
// normalized errors (estimate - truth) / sigma of N and B where found.
//   gyrocal_noise_honesty [SEEDS]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>

#include "calib/noise.h"
#include "estimators/allan.h"
#include "estimators/noise_fit.h"
#include "independent_noise.h"

int main(int argc, char** argv) {
  using namespace gyrocal;
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 50;
  const double N = 2.4, B = 30, fs = 100;
  const int64_t n = 1000000;
  std::array<int, kNoiseSize> found{};
  double zN2 = 0, zB2 = 0;
  int nN = 0, nB = 0, misfits = 0;
  for (int s = 1; s <= seeds; ++s) {
    NoiseTerms white;
    white[kN_deg_rt_h] = N;
    RandomDrift drift(white, fs, 1, 1, 3000 + s);
    const std::vector<double> flicker = testing::FlickerNoise_deg_h(B, n, fs, 4000 + s);
    Samples rate(static_cast<size_t>(n));
    std::deque<double> window;
    double sum = 0;
    for (int64_t i = 0; i < n; ++i) {
      const double x = drift.Next_deg_h() + flicker[static_cast<size_t>(i)];
      window.push_back(x);
      sum += x;
      if (window.size() > 8) {
        sum -= window.front();
        window.pop_front();
      }
      rate[static_cast<size_t>(i)] = 36.0 * std::round(sum / static_cast<double>(window.size()) / 36.0);
    }
    std::vector<AdevPoint> adev;
    const NoiseFitResult f = AnalyseRate(std::move(rate), 1 / fs, 2, &adev);
    const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
    misfits += check.missed > 0;
    if (getenv("GYROCAL_DEBUG_NOISE_BENCH")) fprintf(stderr, "seed %d from %g: N %.4f +- %.4f T_f %g missed %s (%s)\n", s, f.fitted_tau_range_s[0], f.terms[kN_deg_rt_h].value, f.terms[kN_deg_rt_h].sigma.value_or(0), f.filter_T_s.value_or(-1), check.MissedText().c_str(), f.excluded_why.c_str());
    for (int k = 0; k < kNoiseSize; ++k) found[k] += !f.terms[k].undetermined;
    if (!f.terms[kN_deg_rt_h].undetermined) {
      zN2 += std::pow((f.terms[kN_deg_rt_h].value - N) / *f.terms[kN_deg_rt_h].sigma, 2);
      ++nN;
    }
    if (!f.terms[kB_deg_h].undetermined) {
      zB2 += std::pow((f.terms[kB_deg_h].value - B) / *f.terms[kB_deg_h].sigma, 2);
      ++nB;
    }
  }
  std::printf("MEMS-like log (N %g deg/sqrt(h), B %g deg/h, 8-sample average, 0.01 deg/s step), %d seeds\n", N, B,
              seeds);
  for (int k = 0; k < kNoiseSize; ++k) std::printf("  %-20s found in %3d%%\n", kNoise[k].key, 100 * found[k] / seeds);
  std::printf("  rms z of N: %.3f (%d seeds), of B: %.3f (%d seeds); model missed the data in %d seeds\n",
              nN ? std::sqrt(zN2 / nN) : NAN, nN, nB ? std::sqrt(zB2 / nB) : NAN, nB, misfits);
  return 0;
}
