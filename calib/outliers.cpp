#include "calib/outliers.h"

#include "calib/parallel.h"
#include "calib/samples.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace gyrocal {

namespace {

// Robust statistics come from at most this many samples of each half
// (evenly strided): the scale to about 5% (the MAD of 512 samples), at a
// fraction of a full sort.
constexpr size_t kStatSamples = 256;
constexpr size_t kMinBlock = 8;

// The upper median of v (v reordered), exactly nth_element's. From 64
// values on, the median is first bracketed by a sorted sample of 15 (three
// sample places each side of its rank); one pass counts the values below
// the bracket and gathers those inside, and only those few are selected
// from. Where the rank falls outside (rarely), the whole is selected from.
// The selections are most of the outlier scan's time.
double Median(std::vector<double>* v) {
  const size_t n = v->size(), mid = n / 2;
  double* x = v->data();
  if (n >= 64) {
    constexpr int kSample = 15, kSide = 3;
    std::array<double, kSample> sample;
    for (int i = 0; i < kSample; ++i) sample[i] = x[static_cast<size_t>(i) * (n / kSample)];
    std::sort(sample.begin(), sample.end());
    const int at = static_cast<int>(static_cast<double>(mid) / static_cast<double>(n) * (kSample - 1) + 0.5);
    const double lo = sample[std::max(0, at - kSide)], hi = sample[std::min(kSample - 1, at + kSide)];
    thread_local std::vector<double> inside;
    inside.resize(n);
    size_t below = 0, count = 0;
    for (size_t i = 0; i < n; ++i) {  // without branches: the gathered value is overwritten unless inside
      const double y = x[i];
      below += y < lo;
      inside[count] = y;
      count += (y >= lo) & (y <= hi);
    }
    if (below <= mid && mid < below + count) {
      std::nth_element(inside.begin(), inside.begin() + static_cast<long>(mid - below),
                       inside.begin() + static_cast<long>(count));
      return inside[mid - below];
    }
  }
  std::nth_element(x, x + mid, x + n);
  return x[mid];
}

// The median of x[lo..hi) over an even stride.
double StridedMedian(const double* x, size_t lo, size_t hi, std::vector<double>* v) {
  const size_t stride = std::max<size_t>(1, (hi - lo) / kStatSamples);
  v->clear();
  for (size_t i = lo; i < hi; i += stride) v->push_back(x[i]);
  return Median(v);
}

struct RobustLine {
  double level = 0, slope = 0, centre = 0, scale = 0;
  double At(size_t i) const { return level + slope * (static_cast<double>(i) - centre); }
};

// The line through the medians of the two halves, at their centres, and
// the absolute deviations about it of the samples its scale comes from (*v).
RobustLine FitRobustLine(const double* x, size_t n, std::vector<double>* v) {
  v->reserve(2 * kStatSamples + 2);
  const size_t half = n / 2;
  const double m1 = StridedMedian(x, 0, half, v), m2 = StridedMedian(x, half, n, v);
  const double c1 = 0.5 * (static_cast<double>(half) - 1), c2 = 0.5 * static_cast<double>(half + n - 1);
  RobustLine line;
  line.slope = (m2 - m1) / (c2 - c1);
  line.centre = c1;
  line.level = m1;
  const size_t stride = std::max<size_t>(1, n / (2 * kStatSamples));
  v->clear();
  for (size_t i = 0; i < n; i += stride) v->push_back(std::abs(x[i] - line.At(i)));
  return line;
}

double ScaleOf(double deviation) { return 1.4826 * deviation; }

// The largest deviation of x[0..n) from the line, and the sum of x: one
// pass, four lanes of each (the deviations exactly line.At's), in vector
// registers where the processor has them.
struct BlockPass {
  double largest = 0, sum = 0;
};
typedef double Lanes __attribute__((vector_size(32)));
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
BlockPass LargestDeviationAndSum(const double* x, size_t n, const RobustLine& line) {
  Lanes most = {0, 0, 0, 0}, sum = {0, 0, 0, 0};
  // The index as a double counted up (exact below 2^53).
  Lanes at = {0, 1, 2, 3};
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    Lanes v;
    __builtin_memcpy(&v, x + i, sizeof v);
    const Lanes d = v - (line.level + line.slope * (at - line.centre)), back = -d;
    const Lanes size = d < back ? back : d;  // |d| (a NaN stays NaN, and never the largest)
    most = most < size ? size : most;
    sum += v;
    at += 4.0;
  }
  double largest = std::max(std::max(most[0], most[1]), std::max(most[2], most[3]));
  double total = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  for (; i < n; ++i) {
    largest = std::max(largest, std::abs(x[i] - line.At(i)));
    total += x[i];
  }
  return {largest, total};
}

// The index (from offset) of the first NaN or infinity in x[0..n): looked
// for where the block's sum is not finite.
int64_t FirstNonFinite(const double* x, size_t n, int64_t offset) {
  return offset + (std::find_if(x, x + n, [](double v) { return !std::isfinite(v); }) - x);
}

// Whether no sample of the block lies beyond k scales, decided without the
// scale itself: k ScaleOf(median of v) >= the largest deviation exactly when
// at least the upper half of v (from the median's place up) has k
// ScaleOf(v_j) >= it, ScaleOf and the product being monotone. A count is
// cheaper than the median's selection.
bool NoneBeyond(double largest, const std::vector<double>& v, double k) {
  size_t above = 0;
  for (double d : v) above += k * ScaleOf(d) >= largest ? 1 : 0;
  return above >= v.size() - v.size() / 2;
}

// The scan of one block against its robust line (ScanOutlierBlock), each
// outlier set to the line in clip_into (x itself, or nullptr: no clip);
// without `scale_always`, a block found clean by NoneBeyond is left without
// its scale (0). The block's sum, after any clip, comes with it.
OutlierScan ScanBlock(const double* x, double* clip_into, size_t n, double k, int64_t offset, size_t keep_first,
                      std::vector<unsigned char>* flags, bool scale_always) {
  OutlierScan s;
  s.k = k;
  if (flags) flags->assign(n, 0);
  if (n < kMinBlock) {
    s.sum = SumOf(x, n);
    if (!std::isfinite(s.sum)) s.first_non_finite = FirstNonFinite(x, n, offset);
    return s;
  }
  std::vector<double> v;
  RobustLine line = FitRobustLine(x, n, &v);
  const BlockPass pass = LargestDeviationAndSum(x, n, line);
  s.sum = pass.sum;
  if (!std::isfinite(pass.sum)) {  // rare: no rate at all, and no line to clip it to
    s.first_non_finite = FirstNonFinite(x, n, offset);
    return s;
  }
  if (!scale_always && NoneBeyond(pass.largest, v, k)) return s;
  line.scale = ScaleOf(Median(&v));
  if (!(line.scale > 0)) return s;  // a quantized or constant log: no scale to judge by
  s.robust_sigma = line.scale;
  const double limit = k * line.scale;
  if (!(pass.largest > limit)) return s;
  for (size_t i = 0; i < n; ++i) {
    const double at = line.At(i), d = x[i] - at;
    if (!(std::abs(d) > limit)) continue;
    ++s.count;
    if (flags) (*flags)[i] = 1;
    s.largest_sigmas = std::max(s.largest_sigmas, std::abs(d) / line.scale);
    if (s.first.size() < keep_first) s.first.push_back(offset + static_cast<int64_t>(i));
    if (clip_into) {
      s.sum += at - x[i];
      clip_into[i] = at;  // a spike's value is junk: the local level, not the threshold, stands in
      ++s.clipped;
    }
  }
  return s;
}

}  // namespace

void OutlierScan::Merge(const OutlierScan& block, size_t keep_first) {
  if (robust_sigma == 0) robust_sigma = block.robust_sigma;
  count += block.count;
  clipped += block.clipped;
  largest_sigmas = std::max(largest_sigmas, block.largest_sigmas);
  sum += block.sum;
  block_sums.push_back(block.sum);
  if (first_non_finite < 0) first_non_finite = block.first_non_finite;
  for (int64_t i : block.first)
    if (first.size() < keep_first) first.push_back(i);
}

OutlierScan ScanOutlierBlock(double* x, size_t n, double k, bool clip, int64_t offset, size_t keep_first,
                             std::vector<unsigned char>* flags) {
  return ScanBlock(x, clip ? x : nullptr, n, k, offset, keep_first, flags, true);
}

namespace {

OutlierScan ScanSeries(const double* x, double* clip_into, size_t n, double k, size_t keep_first, int threads) {
  // The block starts: full blocks while a full one would remain, the rest
  // in the last.
  std::vector<size_t> starts = {0};
  while (FullBlockReady(n - starts.back())) starts.push_back(starts.back() + kOutlierBlockSamples);
  starts.push_back(n);
  const size_t blocks = starts.size() - 1;
  std::vector<OutlierScan> scans(blocks);
  // Only the first block's scale is reported when all are clean (the
  // messages'); the others' is worked out where a sample may lie beyond it.
  RunTasks(blocks, threads, [&](size_t b) {
    scans[b] = ScanBlock(x + starts[b], clip_into ? clip_into + starts[b] : nullptr, starts[b + 1] - starts[b], k,
                         static_cast<int64_t>(starts[b]), keep_first, nullptr, b == 0);
  });
  OutlierScan all;
  all.k = k;
  for (const OutlierScan& b : scans) all.Merge(b, keep_first);  // in order: the first outliers first
  return all;
}

}  // namespace

OutlierScan ScanOutliers(double* x, size_t n, double k, bool clip, size_t keep_first, int threads) {
  return ScanSeries(x, clip ? x : nullptr, n, k, keep_first, threads);
}

OutlierScan ScanOutliers(const double* x, size_t n, double k, size_t keep_first, int threads) {
  return ScanSeries(x, nullptr, n, k, keep_first, threads);
}

}  // namespace gyrocal
