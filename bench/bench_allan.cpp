// Allan benchmark (not part of the tests):
//   build/bench/gyrocal_bench_allan [samples=1e8]
// Octave taus on a white-noise series: the phase pass, then the fused pass
// per tau on two threads; the phase is written over the rates (8 bytes a
// sample in all).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "calib/rng.h"
#include "estimators/allan.h"

int main(int argc, char** argv) {
  using namespace gyrocal;
  const int64_t n = argc > 1 ? static_cast<int64_t>(std::atof(argv[1])) : 100000000;
  Samples phase;
  phase.reserve(n + 1);
  Rng rng(1);
  for (int64_t k = 0; k < n; ++k) phase.push_back(6.0 + 360.0 * rng.Normal());
  const auto t0 = std::chrono::steady_clock::now();
  RateToPhaseInPlace(&phase, 0.01);
  const auto t1 = std::chrono::steady_clock::now();
  const auto ms = AveragingFactors(TauSpacing::kOctave, n, 0.01, {}, 0, nullptr);
  const auto av = OverlappingAvarFromPhase(phase, 0.01, ms, 2);
  const auto t2 = std::chrono::steady_clock::now();
  const auto adev = AllanDeviation(phase, 0.01, ms, 2);
  const auto t3 = std::chrono::steady_clock::now();
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("%lld samples, %zu octave taus: phase %.3f s, overlapping passes %.3f s (2 threads), "
              "with noise id and confidence %.3f s; adev(tau0) = %.4f\n",
              static_cast<long long>(n), ms.size(), s(t0, t1), s(t1, t2), s(t2, t3), adev.front().adev);
  return av.empty();
}
