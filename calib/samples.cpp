#include "calib/samples.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <thread>

namespace gyrocal {

void ResizeLarge(Samples* v, size_t n) {
  v->resize(n);
  const size_t huge = size_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data() + v->capacity())) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

double SumOf(const double* x, size_t n) {
  // By blocks of 4096 (plain double arithmetic, exact enough for any bias;
  // four partial sums, so that the adds do not wait on each other).
  const size_t block = 4096;
  double total = 0;
  for (size_t b = 0; b < n; b += block) {
    const size_t stop = std::min(n, b + block);
    double s[4] = {0, 0, 0, 0};
    size_t k = b;
    for (; k + 4 <= stop; k += 4)
      for (int j = 0; j < 4; ++j) s[j] += x[k + j];
    for (; k < stop; ++k) s[0] += x[k];
    total += (s[0] + s[1]) + (s[2] + s[3]);
  }
  return total;
}

namespace {

// to[begin, end) set to the running sum of (from - mean) tau0 from `acc`
// (to may be from: each rate is read before its place is written);
// returns the sum past the last. Not inlined: inlined beside a thread's
// start, GCC keeps the running sum in memory, three times slower.
[[gnu::noinline]] double Cumulate(const double* from, double* to, size_t begin, size_t end, double mean,
                                  double tau0_s, double acc) {
  for (size_t k = begin; k < end; ++k) {
    const double y = from[k];
    to[k] = acc;
    acc += (y - mean) * tau0_s;
  }
  return acc;
}

}  // namespace

void RateToPhaseAboutMean(const double* rate, size_t n, double tau0_s, double mean, double* phase, size_t split,
                          double sum_before_split) {
  // A long series is done in two parts on two threads, the second started
  // from the first's sum.
  if (n < (size_t{1} << 20) || split == 0 || split >= n) {
    phase[n] = Cumulate(rate, phase, 0, n, mean, tau0_s, 0.0);
    return;
  }
  const double second_start = (sum_before_split - mean * static_cast<double>(split)) * tau0_s;
  double end_acc = second_start;
  std::thread rest([&] { end_acc = Cumulate(rate, phase, split, n, mean, tau0_s, second_start); });
  Cumulate(rate, phase, 0, split, mean, tau0_s, 0.0);
  rest.join();
  phase[n] = end_acc;
}

void RateToPhaseAboutMean(const double* rate, size_t n, double tau0_s, double mean, double* phase) {
  const size_t half = n < (size_t{1} << 20) ? 0 : n / 2;
  RateToPhaseAboutMean(rate, n, tau0_s, mean, phase, half, half ? SumOf(rate, half) : 0.0);
}

void RateToPhaseAboutMean(double* x, size_t n, double tau0_s, double mean) {
  RateToPhaseAboutMean(x, n, tau0_s, mean, x);  // the phase reuses the rates' memory
}

void RateToPhaseInPlace(double* x, size_t n, double tau0_s) {
  RateToPhaseAboutMean(x, n, tau0_s, SumOf(x, n) / static_cast<double>(n));
}

void RateToPhaseInPlace(Samples* v, double tau0_s) {
  v->push_back(0.0);
  RateToPhaseInPlace(v->data(), v->size() - 1, tau0_s);
}


}  // namespace gyrocal
