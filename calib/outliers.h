// outliers.h: samples far from their neighbours (a DAQ or slip-ring spike, a
// shock, a cable glitch), found robustly: a handful of them moves the Allan
// deviation at every tau and a station's mean, and nothing in either shows it.
//
// A series is scanned in blocks of kOutlierBlockSamples (the last block takes
// what is left, up to twice that). In each block a robust line (the medians
// of its two halves) is the local level, so a plateau, a ramp or a slow drift
// is not taken for scatter; the scale is 1.4826 x the median absolute
// deviation from that line. A sample beyond k scales is an outlier;
// clipped, it takes the line's value there (a spike's value is junk: held at
// the threshold, ten spikes clipped at 8 sigma still raise N by 2% in 3e4
// samples). The
// fit's stations (bin_accumulator.h) and the Allan series
// (estimators/allan_analysis.h) both go through ScanOutlierBlock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrocal {

// 4096 samples: 41 s at 100 Hz, long enough for a scale to 2%, short enough
// that flicker and a random walk move the line little inside it.
constexpr size_t kOutlierBlockSamples = 4096;
// The warning threshold when nothing is clipped: 10 robust sigmas, which
// Gaussian noise passes with probability 1.5e-23.
constexpr double kOutlierWarnSigmas = 10.0;

struct OutlierScan {
  double k = 0;              // the threshold, in robust sigmas
  int64_t count = 0;         // samples beyond it
  int64_t clipped = 0;       // of those, set to the line (clip)
  std::vector<int64_t> first;  // the indices of the first few
  double robust_sigma = 0;   // the first block's scale (for messages; 0: none; ScanOutliers:
                             // the first block whose scale was worked out)
  double largest_sigmas = 0; // the farthest sample, in its block's scales
  double sum = 0;            // of the samples scanned, after any clip (a mean for free)
  int64_t first_non_finite = -1;  // the first NaN or infinite sample's index (-1: none), found before any clip
  std::vector<double> block_sums;  // each block's sum, in order (ScanOutliers: blocks of kOutlierBlockSamples)
  // Adds the scan of a later block (its indices already offset).
  void Merge(const OutlierScan& block, size_t keep_first = 5);
};

// True while a streamed series holds enough to scan a full block and still
// leave a full one: the blocks a stream scans are then those of the whole
// series scanned at once.
constexpr bool FullBlockReady(size_t pending) { return pending >= 2 * kOutlierBlockSamples; }

// Scans x[0..n) as one block, indices reported from `offset`; with clip,
// each outlier is set to the line. A block whose scale is zero
// (a quantized log mostly at one level) has no outliers.
// With flags, (*flags)[i] is set to 1 for each outlier i (and 0 for the
// others).
OutlierScan ScanOutlierBlock(double* x, size_t n, double k, bool clip, int64_t offset = 0, size_t keep_first = 5,
                             std::vector<unsigned char>* flags = nullptr);

// Scans a whole series block by block (see above), the blocks shared
// among `threads`; the result is the same for any number.
OutlierScan ScanOutliers(double* x, size_t n, double k, bool clip, size_t keep_first = 5, int threads = 1);
// The same, reading x only (nothing clipped).
OutlierScan ScanOutliers(const double* x, size_t n, double k, size_t keep_first = 5, int threads = 1);

}  // namespace gyrocal
