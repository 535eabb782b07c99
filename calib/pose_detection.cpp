#include "calib/pose_detection.h"

#include <algorithm>
#include <cmath>

#include "calib/error.h"

namespace gyrocal {

double MedianInterval_s(const std::vector<double>& t_s) {
  if (t_s.size() < 2) return 0.0;
  std::vector<double> dt(t_s.size() - 1);
  for (size_t k = 0; k + 1 < t_s.size(); ++k) dt[k] = t_s[k + 1] - t_s[k];
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

namespace {

// Prefix sums of three channels and their squares: the variance over any
// span in O(1).
class WindowVariance {
 public:
  explicit WindowVariance(const std::array<std::vector<double>, 3>& x) : n_(x[0].size()) {
    for (int i = 0; i < 3; ++i) {
      sum_[i].assign(n_ + 1, 0.0);
      sq_[i].assign(n_ + 1, 0.0);
      // Less the first sample, so the sums stay small against their squares.
      const double x0 = n_ ? x[i][0] : 0.0;
      for (size_t k = 0; k < n_; ++k) {
        const double v = x[i][k] - x0;
        sum_[i][k + 1] = sum_[i][k] + v;
        sq_[i][k + 1] = sq_[i][k] + v * v;
      }
    }
  }
  // The norm of the three channels' variances over [a, b).
  double Score(size_t a, size_t b) const {
    const double m = static_cast<double>(b - a);
    double s2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double mean = (sum_[i][b] - sum_[i][a]) / m;
      const double var = std::max(0.0, (sq_[i][b] - sq_[i][a]) / m - mean * mean);
      s2 += var * var;
    }
    return std::sqrt(s2);
  }

 private:
  size_t n_;
  std::array<std::vector<double>, 3> sum_, sq_;
};

// A channel with its single-sample spikes (beyond 10 robust sigmas of the
// median of five around them) replaced by that median: a burst of spikes in
// a pose would otherwise cut it in two. A smooth turn stays (its samples lie
// near the median of their neighbours); the scale is the successive
// differences' MAD over the whole log, which the still poses set.
std::array<std::vector<double>, 3> Despiked(const std::array<std::vector<double>, 3>& x) {
  std::array<std::vector<double>, 3> out = x;
  for (int i = 0; i < 3; ++i) {
    const std::vector<double>& v = x[i];
    if (v.size() < 5) continue;
    std::vector<double> d(v.size() - 1);
    for (size_t k = 0; k + 1 < v.size(); ++k) d[k] = std::abs(v[k + 1] - v[k]);
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const double sigma = 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
    if (!(sigma > 0)) continue;
    for (size_t k = 2; k + 2 < v.size(); ++k) {
      std::array<double, 5> w = {v[k - 2], v[k - 1], v[k], v[k + 1], v[k + 2]};
      std::nth_element(w.begin(), w.begin() + 2, w.end());
      if (std::abs(v[k] - w[2]) > 10.0 * sigma) out[i][k] = w[2];
    }
  }
  return out;
}

std::vector<float> CentredScores(const WindowVariance& wv, size_t n, int half, double scale) {
  std::vector<float> out(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t a = k >= static_cast<size_t>(half) ? k - half : 0;
    const size_t b = std::min(n, k + half + 1);
    out[k] = static_cast<float>(wv.Score(a, b) / scale);
  }
  return out;
}

}  // namespace

StillnessScores ComputeStillness(const ImuSamples& s, double window_s, double initial_static_s) {
  const size_t n = s.size();
  const double dt = MedianInterval_s(s.t_s);
  if (n < 16 || dt <= 0.0) throw Error(s.path, 0, "too few samples for an IMU session");
  StillnessScores out;
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * window_s / dt)));
  out.window = 2 * half + 1;
  const WindowVariance acc(Despiked(s.acc)), gyro(Despiked(s.rate));
  // The initial interval's own scores, window by window: its mean is the unit.
  size_t init_end = 0;
  while (init_end < n && s.t_s[init_end] - s.t_s[0] < initial_static_s) ++init_end;
  double acc_sum = 0, gyro_sum = 0;
  int windows = 0;
  for (size_t a = 0; a + out.window <= init_end; a += out.window, ++windows) {
    acc_sum += acc.Score(a, a + out.window);
    gyro_sum += gyro.Score(a, a + out.window);
  }
  if (windows < 3)
    throw Error(s.path, 0,
                "the initial static interval (" + std::to_string(initial_static_s) +
                    " s, the plan's initial_static_s) holds fewer than 3 detector windows");
  // A floor: quantized data can be exactly still in a window.
  out.initial_acc_var = std::max(acc_sum / windows, 1e-30);
  out.initial_gyro_var = std::max(gyro_sum / windows, 1e-30);
  out.acc = CentredScores(acc, n, half, out.initial_acc_var);
  out.gyro = CentredScores(gyro, n, half, out.initial_gyro_var);
  return out;
}

namespace {

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The samples of [begin, end) beyond kPoseOutlierSigmas of the channel's
// median, the scale from the successive differences' MAD (which a spike
// moves little): marked in `bad`.
void MarkSpikes(const std::vector<double>& x, int64_t begin, int64_t end, std::vector<char>* bad) {
  std::vector<double> v(x.begin() + begin, x.begin() + end), d;
  for (size_t k = 1; k < v.size(); ++k) d.push_back(std::abs(v[k] - v[k - 1]));
  const double sigma = 1.4826 * Median(d) / std::sqrt(2.0);
  if (!(sigma > 0)) return;  // quantized and still: nothing stands out
  const double mid = Median(v);
  for (size_t k = 0; k < v.size(); ++k)
    if (std::abs(v[k] - mid) > kPoseOutlierSigmas * sigma) (*bad)[k] = 1;
}

StaticPose MakePose(const ImuSamples& s, int64_t begin, int64_t end) {
  StaticPose p;
  p.begin = begin, p.end = end;
  p.t_begin_s = s.t_s[begin], p.t_end_s = s.t_s[end - 1];
  std::vector<char> bad(static_cast<size_t>(end - begin), 0);
  for (int i = 0; i < 3; ++i) MarkSpikes(s.acc[i], begin, end, &bad), MarkSpikes(s.rate[i], begin, end, &bad);
  for (size_t k = 0; k < bad.size(); ++k)
    if (bad[k] && !p.outliers++) p.first_outlier_s = s.t_s[begin + k];
  const double m = static_cast<double>(end - begin - p.outliers);
  for (int i = 0; i < 3; ++i) {
    double sa = 0, sr = 0, sq = 0;
    for (int64_t k = begin; k < end; ++k)
      if (!bad[k - begin]) sa += s.acc[i][k], sr += s.rate[i][k];
    p.acc_mean(i) = sa / m, p.rate_mean(i) = sr / m;
    for (int64_t k = begin; k < end; ++k)
      if (!bad[k - begin]) sq += (s.acc[i][k] - p.acc_mean(i)) * (s.acc[i][k] - p.acc_mean(i));
    p.acc_sem(i) = std::sqrt(sq / std::max(1.0, m - 1.0) / m);
  }
  return p;
}

}  // namespace

StaticPose PoseOf(const ImuSamples& s, int64_t begin, int64_t end) { return MakePose(s, begin, end); }

namespace {

// Prefix sums of one channel: the mean over any span in O(1).
std::vector<double> PrefixSums(const std::vector<double>& x) {
  std::vector<double> out(x.size() + 1, 0.0);
  for (size_t k = 0; k < x.size(); ++k) out[k + 1] = out[k] + (x[k] - x[0]);  // less x[0]: small sums
  return out;
}

}  // namespace

StillStart FindStillStart(const ImuSamples& s, double window_s, double acc_limit, double rate_limit) {
  StillStart out;
  const size_t n = s.size();
  const double dt = MedianInterval_s(s.t_s);
  if (n < 2 || !(dt > 0)) return out;
  out.still_s = s.t_s[n - 1] - s.t_s[0];
  const size_t w = static_cast<size_t>(std::max(1L, std::lround(window_s / dt)));
  if (3 * w > n) return out;
  const std::array<std::vector<double>, 3> acc = Despiked(s.acc), rate = Despiked(s.rate);
  std::array<std::vector<double>, 6> sums;
  for (int i = 0; i < 3; ++i) sums[i] = PrefixSums(acc[i]), sums[3 + i] = PrefixSums(rate[i]);
  auto mean = [&](int c, size_t a) { return (sums[c][a + w] - sums[c][a]) / static_cast<double>(w); };
  std::array<double, 6> ref{};
  for (int c = 0; c < 6; ++c) ref[c] = mean(c, w);
  for (size_t a = w; a + w <= n; ++a)
    for (int c = 0; c < 6; ++c) {
      const double d = std::abs(mean(c, a) - ref[c]);
      if (!(d <= (c < 3 ? acc_limit : rate_limit))) {
        out.departs = true, out.gyro = c >= 3, out.axis = c % 3, out.departure = d;
        out.still_s = s.t_s[a + w - 1] - s.t_s[0];  // where the departure is first seen
        return out;
      }
    }
  return out;
}

std::vector<StaticPose> FindStaticPoses(const ImuSamples& s, const StillnessScores& scores, double threshold,
                                        double min_s) {
  std::vector<StaticPose> poses;
  const int64_t n = static_cast<int64_t>(s.size());
  int64_t k = 0;
  while (k < n) {
    while (k < n && !(scores.acc[k] < threshold && scores.gyro[k] < threshold)) ++k;
    const int64_t begin = k;
    while (k < n && scores.acc[k] < threshold && scores.gyro[k] < threshold) ++k;
    if (k - begin >= 2 && s.t_s[k - 1] - s.t_s[begin] >= min_s) poses.push_back(MakePose(s, begin, k));
  }
  return poses;
}

}  // namespace gyrocal
