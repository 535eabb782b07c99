// samples.h: the array type of long sample series (rates, then the phase
// written over them).
//
// A std::vector whose resize() leaves new elements uninitialized: a series
// can be sized at a bound on its length and filled by several threads at
// their own offsets, and the pages the bound reserves beyond what is
// written are never touched (fresh pages are what costs on these machines,
// not address space).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace gyrocal {

template <typename T>
struct UninitializedAllocator : std::allocator<T> {
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() noexcept = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  // Default construction leaves the value as it is (uninitialized).
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <typename T, typename U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept {
  return true;
}
template <typename T, typename U>
bool operator!=(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept {
  return false;
}

using Samples = std::vector<double, UninitializedAllocator<double>>;

// A read-only view of a series held elsewhere (a Samples, a std::vector or
// part of one).
class SeriesView {
 public:
  SeriesView(const double* data, size_t size) : data_(data), size_(size) {}
  template <typename Alloc>
  SeriesView(const std::vector<double, Alloc>& v) : data_(v.data()), size_(v.size()) {}  // NOLINT: implicit
  const double* data() const { return data_; }
  size_t size() const { return size_; }
  const double& operator[](size_t i) const { return data_[i]; }
  const double* begin() const { return data_; }
  const double* end() const { return data_ + size_; }

 private:
  const double* data_;
  size_t size_;
};

// Sizes v at n elements without touching them, and asks for huge pages for
// the block (a first touch of fresh memory is slow on these machines, and
// a 2 MB page costs one fault instead of 512).
void ResizeLarge(Samples* v, size_t n);

// Phase (integrated rate minus its mean) of a rate series sampled every
// tau0_s, written over the rates: N + 1 points, 8 bytes a sample in all
// (reserve one more element beforehand to avoid a copy).
void RateToPhaseInPlace(Samples* rate_then_phase, double tau0_s);
// The same over x[0 .. n), the phase's last point written to x[n].
void RateToPhaseInPlace(double* x, size_t n, double tau0_s);
// The same about a mean already known (an outlier scan's sum / n).
void RateToPhaseAboutMean(double* x, size_t n, double tau0_s, double mean);
// The same into phase[0 .. n] (n + 1 points), the rates only read.
void RateToPhaseAboutMean(const double* rate, size_t n, double tau0_s, double mean, double* phase);
// The same with the sum of rate[0 .. split) already known (an outlier
// scan's), where a long series is cut in two for two threads.
void RateToPhaseAboutMean(const double* rate, size_t n, double tau0_s, double mean, double* phase, size_t split,
                          double sum_before_split);
// The sum of x[0 .. n), by blocks (exact enough for any bias).
double SumOf(const double* x, size_t n);

// Samples missing in a step between two rows of a series sampled every
// interval_s: none for a step up to 1.5 intervals, else the whole intervals
// it spans, less one.
inline int64_t MissingInStep(double step_s, double interval_s) {
  return step_s <= 1.5 * interval_s ? 0 : static_cast<int64_t>(std::llround(step_s / interval_s)) - 1;
}

}  // namespace gyrocal
