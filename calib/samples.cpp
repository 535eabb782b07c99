#include "calib/samples.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

namespace gyrocal {

void ResizeLarge(Samples* v, size_t n) {
  v->resize(n);
  const size_t huge = size_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data() + v->capacity())) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void RateToPhaseInPlace(double* x, size_t n, double tau0_s) {
  // The mean by blocks (plain double arithmetic, exact enough for any bias),
  // then the cumulative sum of the residuals written over the rates: the
  // phase reuses the rates' memory.
  const size_t block = 4096;
  double mean = 0;
  for (size_t b = 0; b < n; b += block) {
    double s = 0;
    for (size_t k = b; k < std::min(n, b + block); ++k) s += x[k];
    mean += s;
  }
  mean /= static_cast<double>(n);
  double acc = 0;
  for (size_t k = 0; k < n; ++k) {
    const double y = x[k];
    x[k] = acc;
    acc += (y - mean) * tau0_s;
  }
  x[n] = acc;
}

void RateToPhaseInPlace(Samples* v, double tau0_s) {
  v->push_back(0.0);
  RateToPhaseInPlace(v->data(), v->size() - 1, tau0_s);
}


}  // namespace gyrocal
