// Noise identification over many seeds on a MEMS-like static log: white
// noise N and flicker B (drawn by the FFT generator, tests/independent_noise.h)
// behind an 8-sample moving average and a 0.01 deg/s output step, 1e6 samples
// at 100 Hz. Prints how often each term is found and the rms of the
// normalized errors (estimate - truth) / sigma of N and B where found.
// With `lowpass`, a first-order low-pass of time constant 0.04 s takes the
// moving average's place.
// `each` prints every seed's N, filter T_f and misses.
//   gyrocal_noise_honesty [SEEDS] [average|lowpass] [each]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <string>

#include "calib/noise.h"
#include "estimators/allan.h"
#include "estimators/allan_analysis.h"
#include "estimators/noise_fit.h"
#include "independent_noise.h"

int main(int argc, char** argv) {
  using namespace gyrocal;
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 50;
  const bool lowpass = argc > 2 && std::string(argv[2]) == "lowpass";
  const bool each = argc > 3 && std::string(argv[3]) == "each";
  const double alpha = std::exp(-0.01 / 0.04);
  const double N = 2.4, B = 30, fs = 100;
  const int64_t n = 1000000;
  std::array<int, kNoiseSize> found{};
  double zN2 = 0, zB2 = 0, zN = 0, zB = 0;
  int nN = 0, nB = 0, misfits = 0;
  for (int s = 1; s <= seeds; ++s) {
    NoiseTerms white;
    white[kN_deg_rt_h] = N;
    RandomDrift drift(white, fs, 1, 1, 3000 + s);
    const std::vector<double> flicker = testing::FlickerNoise_deg_h(B, n, fs, 4000 + s);
    Samples rate(static_cast<size_t>(n));
    std::deque<double> window;
    double sum = 0, filtered = 0;
    for (int64_t i = 0; i < n; ++i) {
      const double x = drift.Next_deg_h() + flicker[static_cast<size_t>(i)];
      window.push_back(x);
      sum += x;
      if (window.size() > 8) {
        sum -= window.front();
        window.pop_front();
      }
      filtered = i == 0 ? x : alpha * filtered + (1 - alpha) * x;
      const double out = lowpass ? filtered : sum / static_cast<double>(window.size());
      rate[static_cast<size_t>(i)] = 36.0 * std::round(out / 36.0);
    }
    const AllanAnalysis a = AnalyseAllan(std::move(rate), 1 / fs, AllanAnalysisOptions{});
    const std::vector<AdevPoint>& adev = a.adev;
    const NoiseFitResult& f = a.fit;
    const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
    misfits += check.missed > 0;
    if (each) std::fprintf(stderr, "seed %d from %g: N %.4f +- %.4f T_f %g missed %s (%s)\n", s, f.fitted_tau_range_s[0], f.terms[kN_deg_rt_h].value, f.terms[kN_deg_rt_h].sigma.value_or(0), f.filter_T_s.value_or(-1), check.MissedText().c_str(), f.excluded_why.c_str());
    for (int k = 0; k < kNoiseSize; ++k) found[k] += !f.terms[k].undetermined;
    if (!f.terms[kN_deg_rt_h].undetermined) {
      const double z = (f.terms[kN_deg_rt_h].value - N) / *f.terms[kN_deg_rt_h].sigma;
      zN += z;
      zN2 += z * z;
      ++nN;
    }
    if (!f.terms[kB_deg_h].undetermined) {
      const double z = (f.terms[kB_deg_h].value - B) / *f.terms[kB_deg_h].sigma;
      zB += z;
      zB2 += z * z;
      ++nB;
    }
  }
  std::printf("MEMS-like log (N %g deg/sqrt(h), B %g deg/h, %s, 0.01 deg/s step), %d seeds\n", N, B,
              lowpass ? "first-order low-pass T_c 0.04 s" : "8-sample average", seeds);
  for (int k = 0; k < kNoiseSize; ++k) std::printf("  %-20s found in %3d%%\n", kNoise[k].key, 100 * found[k] / seeds);
  std::printf("  z = (estimate - truth) / sigma: N rms %.3f mean %+.2f (%d seeds), B rms %.3f mean %+.2f (%d seeds)\n",
              nN ? std::sqrt(zN2 / nN) : NAN, nN ? zN / nN : NAN, nN, nB ? std::sqrt(zB2 / nB) : NAN, nB ? zB / nB : NAN, nB);
  std::printf("  the model missed the data (beyond twice its 68%% bounds) in %d seeds\n", misfits);
  return 0;
}
