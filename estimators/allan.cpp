#include "estimators/allan.h"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>

#include "calib/parallel.h"

namespace gyrocal {

Samples PhaseFromRate(const std::vector<double>& rate, double tau0_s) {
  Samples x;
  x.reserve(rate.size() + 1);
  x.assign(rate.begin(), rate.end());
  RateToPhaseInPlace(&x, tau0_s);
  return x;
}

namespace {

typedef double Lanes __attribute__((vector_size(32)));  // four terms, one AVX2 register

// Four doubles from anywhere as one vector. Returned by value, the loads
// stay in registers (written into an array in place, GCC kept the array in
// memory, twice the passes' time). Always inlined, it has no ABI for the
// plain build's warning to be about.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
[[gnu::always_inline]] inline Lanes LoadLanes(const double* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}

// The sums of squared second differences of G factors in octaves (m, 2m,
// .., 2^(G-1) m) over i in [i0, end), end a multiple of 4 from i0: the
// stretches m, 2m, .. 2^G m ahead are each read once for the factors that
// share them (2m ahead is the first factor's far tap and the second's near
// one). Each factor's four lanes take the same terms in the same order as
// a pass of its own.
template <int G>
[[gnu::always_inline]] inline void OctaveSums(const double* x, int64_t m, int64_t i0, int64_t end, double* acc) {
  const double* p[G + 2];
  p[0] = x;
  for (int t = 1; t <= G + 1; ++t) p[t] = x + (m << (t - 1));
  Lanes s[G];
  for (int j = 0; j < G; ++j) s[j] = LoadLanes(acc + 4 * j);
  for (int64_t i = i0; i < end; i += 4) {
    Lanes v[G + 2];
    for (int t = 0; t < G + 2; ++t) v[t] = LoadLanes(p[t] + i);
    for (int j = 0; j < G; ++j) {
      const Lanes d = v[j + 2] - 2.0 * v[j + 1] + v[0];
      s[j] += d * d;
    }
  }
  for (int j = 0; j < G; ++j) __builtin_memcpy(acc + 4 * j, &s[j], sizeof s[j]);
}

[[gnu::always_inline]] inline void OctaveSums(int g, const double* x, int64_t m, int64_t i0, int64_t end,
                                              double* acc) {
  switch (g) {
    case 4: return OctaveSums<4>(x, m, i0, end, acc);
    case 3: return OctaveSums<3>(x, m, i0, end, acc);
    case 2: return OctaveSums<2>(x, m, i0, end, acc);
    default: return OctaveSums<1>(x, m, i0, end, acc);
  }
}
#pragma GCC diagnostic pop

// For each k, sums[k] = sum_i (x[i+2m] - 2 x[i+m] + x[i])^2 over i <
// terms[k], m = ms[k]: four accumulators a factor (one 4-wide vector where
// the processor has AVX2). The factors go through i together, a block at a
// time, so that the block and the stretches m and 2m ahead are read from
// memory once for all the factors that are near enough to share them;
// factors in octaves go up to four at a time (OctaveSums). Each factor's
// sums see the same terms in the same order as a pass of its own.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void SecondDifferenceSums(const double* x, const int64_t* ms, const int64_t* terms, size_t count, double* sums) {
  constexpr int64_t kBlock = 2048;  // 16 kB of phase: the block stays in L1 across the factors
  std::vector<double> acc(4 * count, 0.0);
  std::vector<int64_t> ends(count);  // the terms of the 4-lane part
  int64_t longest = 0;
  for (size_t k = 0; k < count; ++k) longest = std::max(longest, ends[k] = terms[k] / 4 * 4);
  for (int64_t i0 = 0; i0 < longest; i0 += kBlock) {
    for (size_t k = 0; k < count;) {
      int g = 1;  // the factors from k in octaves, at most four
      while (g < 4 && k + g < count && ms[k + g] == 2 * ms[k + g - 1]) ++g;
      // Together up to the longest one's end (the fewest terms), then each
      // on to its own.
      const int64_t together = std::min(i0 + kBlock, ends[k + g - 1]);
      if (together > i0) OctaveSums(g, x, ms[k], i0, together, &acc[4 * k]);
      for (int j = 0; j < g; ++j) {
        const int64_t from = std::max(i0, together), to = std::min(i0 + kBlock, ends[k + j]);
        if (to > from) OctaveSums(1, x, ms[k + j], from, to, &acc[4 * (k + j)]);
      }
      k += g;
    }
  }
  for (size_t k = 0; k < count; ++k) {
    const int64_t m = ms[k];
    for (int64_t i = ends[k]; i < terms[k]; ++i) {
      const double d = x[i + 2 * m] - 2.0 * x[i + m] + x[i];
      acc[4 * k] += d * d;
    }
    sums[k] = (acc[4 * k] + acc[4 * k + 1]) + (acc[4 * k + 2] + acc[4 * k + 3]);
  }
}

// The factors split into `groups` sets of about equal work (terms), the
// longest passes dealt first: by units of up to four factors in octaves
// (m, 2m, ..), kept together and in order so that SecondDifferenceSums can
// take them at once.
std::vector<std::vector<size_t>> SplitByWork(const std::vector<int64_t>& ms, const std::vector<int64_t>& terms,
                                             int groups) {
  std::vector<size_t> by_m(ms.size());
  for (size_t i = 0; i < by_m.size(); ++i) by_m[i] = i;
  std::stable_sort(by_m.begin(), by_m.end(), [&](size_t a, size_t b) { return ms[a] < ms[b]; });
  std::vector<std::vector<size_t>> units;
  std::vector<int64_t> unit_terms;
  for (size_t i : by_m) {
    const bool next_octave = !units.empty() && units.back().size() < 4 && ms[i] == 2 * ms[units.back().back()];
    if (!next_octave) {
      units.emplace_back();
      unit_terms.push_back(0);
    }
    units.back().push_back(i);
    unit_terms.back() += terms[i];
  }
  std::vector<size_t> order(units.size());
  for (size_t u = 0; u < order.size(); ++u) order[u] = u;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return unit_terms[a] > unit_terms[b]; });
  std::vector<std::vector<size_t>> out(std::max(1, groups));
  std::vector<int64_t> load(out.size(), 0);
  for (size_t u : order) {
    const size_t g = std::min_element(load.begin(), load.end()) - load.begin();
    out[g].insert(out[g].end(), units[u].begin(), units[u].end());
    load[g] += unit_terms[u];
  }
  return out;
}

// The overlapping Allan variance at the factors ms: `groups` blocked passes
// (run(g) computes group g into out), for the callers to spread over threads.
class AvarPasses {
 public:
  AvarPasses(SeriesView phase, double tau0_s, const std::vector<int64_t>& ms, int groups)
      : phase_(phase), ms_(ms), terms_(ms.size()), out_(ms.size()) {
    for (size_t k = 0; k < ms.size(); ++k) {
      terms_[k] = ms[k] >= 1 ? static_cast<int64_t>(phase.size()) - 2 * ms[k] : 0;
      out_[k].tau_s = ms[k] * tau0_s;
    }
    std::vector<int64_t> work(terms_);
    for (auto& w : work) w = std::max<int64_t>(0, w);
    groups_ = SplitByWork(ms, work, groups);
  }
  size_t groups() const { return groups_.size(); }
  void Run(size_t g) {
    std::vector<int64_t> m, terms;
    for (size_t k : groups_[g])
      if (terms_[k] >= 1) {
        m.push_back(ms_[k]);
        terms.push_back(terms_[k]);
      }
    std::vector<double> sums(m.size());
    SecondDifferenceSums(phase_.data(), m.data(), terms.data(), m.size(), sums.data());
    size_t j = 0;
    for (size_t k : groups_[g]) {
      if (terms_[k] < 1) continue;  // m too large (or below 1): no term
      AvarPoint& p = out_[k];
      p.avar = sums[j++] / (2.0 * p.tau_s * p.tau_s * terms_[k]);
      p.clusters = terms_[k];
    }
  }
  const std::vector<AvarPoint>& out() const { return out_; }

 private:
  SeriesView phase_;
  const std::vector<int64_t>& ms_;
  std::vector<int64_t> terms_;
  std::vector<AvarPoint> out_;
  std::vector<std::vector<size_t>> groups_;
};

}  // namespace

std::vector<AvarPoint> OverlappingAvarFromPhase(SeriesView phase, double tau0_s,
                                                const std::vector<int64_t>& ms, int threads) {
  AvarPasses passes(phase, tau0_s, ms, std::max(1, threads));
  RunTasks(passes.groups(), threads, [&](size_t g) { passes.Run(g); });
  return passes.out();
}

AvarPoint OverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m) {
  return OverlappingAvarFromPhase(PhaseFromRate(rate, tau0_s), tau0_s, {m}, 1).front();
}

AvarPoint NonOverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m) {
  AvarPoint p;
  p.tau_s = m * tau0_s;
  const int64_t blocks = static_cast<int64_t>(rate.size()) / m;
  if (blocks < 2) return p;
  std::vector<double> avg(blocks, 0.0);
  for (int64_t j = 0; j < blocks; ++j) {
    for (int64_t k = 0; k < m; ++k) avg[j] += rate[j * m + k];
    avg[j] /= m;
  }
  double sum = 0;
  for (int64_t j = 0; j + 1 < blocks; ++j) sum += (avg[j + 1] - avg[j]) * (avg[j + 1] - avg[j]);
  p.avar = sum / (2.0 * (blocks - 1));
  p.clusters = blocks - 1;
  return p;
}

std::vector<int64_t> AveragingFactors(TauSpacing spacing, int64_t n, double tau0_s,
                                      const std::vector<double>& taus_s, int64_t max_all, bool* capped) {
  const int64_t m_max = (n - 1) / 2;  // at least two terms in the overlapping sum
  std::vector<int64_t> ms;
  if (capped) *capped = false;
  switch (spacing) {
    case TauSpacing::kOctave:
      for (int64_t m = 1; m <= m_max; m *= 2) ms.push_back(m);
      break;
    case TauSpacing::kDecade:
      for (int64_t d = 1; d <= m_max; d *= 10)
        for (int64_t f : {1, 2, 5})
          if (f * d <= m_max) ms.push_back(f * d);
      break;
    case TauSpacing::kAll: {
      const int64_t top = std::min(m_max, max_all);
      if (capped) *capped = top < m_max;
      for (int64_t m = 1; m <= top; ++m) ms.push_back(m);
      break;
    }
    case TauSpacing::kList:
      for (double t : taus_s) ms.push_back(std::max<int64_t>(1, std::llround(t / tau0_s)));
      break;
  }
  return ms;
}

// The method works from 30 blocks, but with 30 to 100 its answer is often a
// neighbouring type; past that the last reliable type is kept.
constexpr int64_t kMinBlocksForNoiseId = 100;
constexpr int64_t kNoiseIdMaxBlocks = 100000;

bool IdentifyNoise(SeriesView phase, double tau0_s, int64_t m, int* alpha) {
  const int64_t n = static_cast<int64_t>(phase.size()) - 1;
  int64_t blocks = n / m;
  if (blocks < kMinBlocksForNoiseId) return false;
  // 1e5 blocks give the lag-1 autocorrelation to about 0.003, far inside
  // the 0.25 steps between the types.
  blocks = std::min<int64_t>(blocks, kNoiseIdMaxBlocks);
  // Rate averaged in blocks of m (from the phase), then a line removed.
  // (The passes below are fused where the order of every sum allows it.)
  std::vector<double> z(blocks);
  double mean = 0;
  {
    double st = 0, sz = 0, stt = 0, stz = 0;
    for (int64_t j = 0; j < blocks; ++j) {
      z[j] = (phase[(j + 1) * m] - phase[j * m]) / (m * tau0_s);
      st += j;
      sz += z[j];
      stt += double(j) * j;
      stz += j * z[j];
    }
    const double nb = blocks, den = nb * stt - st * st;
    const double b = den > 0 ? (nb * stz - st * sz) / den : 0.0;
    const double a = (sz - b * st) / nb;
    for (int64_t j = 0; j < blocks; ++j) {
      z[j] -= a + b * j;
      mean += z[j];
    }
  }
  for (int d = 0;; ++d) {
    mean /= z.size();
    double num = 0, den = 0;
    for (size_t i = 0; i < z.size(); ++i) {
      den += (z[i] - mean) * (z[i] - mean);
      if (i + 1 < z.size()) num += (z[i] - mean) * (z[i + 1] - mean);
    }
    const double r1 = den > 0 ? num / den : 0.0;
    const double rho = r1 / (1.0 + r1);
    if (rho < 0.25 || d >= 2) {
      *alpha = std::clamp(static_cast<int>(-std::lround(2.0 * rho)) - 2 * d, -2, 2);
      return true;
    }
    mean = 0;  // of the differenced series, summed as it is made
    for (size_t i = 0; i + 1 < z.size(); ++i) {
      z[i] = z[i + 1] - z[i];
      mean += z[i];
    }
    z.pop_back();
  }
}

namespace {

// Greenhall and Riley, "Uncertainty of stability variances based on finite
// differences" (2003): eqs. (7)-(10) and tables 2-3, for the unmodified
// overlapping Allan variance (d = 2, F = m, S = m).
double Sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha) {
    case 2: return -a;
    case 1: return t == 0 ? 0.0 : t * t * std::log(a);
    case 0: return a * a * a;
    case -1: return t == 0 ? 0.0 : t * t * t * t * std::log(a);
    case -2: return a * a * a * a * a;
    case -3: return t == 0 ? 0.0 : std::pow(t, 6) * std::log(a);
    case -4: return std::pow(a, 7);
  }
  return 0.0;
}
// F <= 0 stands for F = infinity.
double Sx(double t, double F, int alpha) {
  if (F <= 0) return Sw(t, alpha + 2);
  return F * F * (2.0 * Sw(t, alpha) - Sw(t - 1.0 / F, alpha) - Sw(t + 1.0 / F, alpha));
}
double Sz(double t, double F, int alpha) {  // d = 2
  return 6.0 * Sx(t, F, alpha) - 4.0 * Sx(t - 1.0, F, alpha) - 4.0 * Sx(t + 1.0, F, alpha) + Sx(t - 2.0, F, alpha) +
         Sx(t + 2.0, F, alpha);
}
double BasicSum(double J, double M, double S, double F, int alpha) {
  double sum = std::pow(Sz(0, F, alpha), 2) + (1.0 - J / M) * std::pow(Sz(J / S, F, alpha), 2);
  for (int j = 1; j < static_cast<int>(J); ++j) sum += 2.0 * (1.0 - j / M) * std::pow(Sz(j / S, F, alpha), 2);
  return sum;
}

}  // namespace

double GreenhallEdf(int alpha, int64_t m_int, int64_t n_phase) {
  const double m = static_cast<double>(m_int), N = static_cast<double>(n_phase);
  const int d = 2;
  const double F = m, S = m;
  const double L = m / F + m * d;
  const double M = 1 + std::floor(S * (N - L) / m);
  const double J = std::min(M, (d + 1) * S);
  const double J_max = 100;
  const double r = M / S;
  if (alpha <= 0) {
    if (J <= J_max) {
      const double Fp = m * (d + 1) <= J_max ? m : 0.0;  // 0: infinity
      return 1.0 / (BasicSum(J, M, S, Fp, alpha) / (std::pow(Sz(0, Fp, alpha), 2) * M));
    }
    if (r > d + 1) {
      // Table 2, d = 2: (a0, a1) for alpha = 0, -1, -2.
      const double a0 = alpha == 0 ? 2.0 / 3.0 : alpha == -1 ? 0.852 : 1.079;
      const double a1 = alpha == 0 ? 1.0 / 3.0 : alpha == -1 ? 0.375 : 0.368;
      return 1.0 / ((1.0 / r) * (a0 - a1 / r));
    }
    const double mp = J_max / r;
    return 1.0 / (BasicSum(J_max, J_max, mp, 0.0, alpha) / (std::pow(Sz(0, 0.0, alpha), 2) * J_max));
  }
  if (alpha == 1) {
    const double b0 = 15.23, b1 = 12.0;  // table 3, d = 2
    if (J <= J_max) return 1.0 / (BasicSum(J, M, S, m, 1) / (std::pow(Sz(0, m, 1), 2) * M));
    if (r > d + 1) {
      const double a0 = 790.0, a1 = 410.0;  // table 2, alpha = 1, d = 2
      return 1.0 / ((1.0 / (std::pow(b0 + b1 * std::log(m), 2) * r)) * (a0 - a1 / r));
    }
    const double mp = J_max / r;
    return 1.0 / (BasicSum(J_max, J_max, mp, mp, 1) / (std::pow(b0 + b1 * std::log(m), 2) * J_max));
  }
  // alpha = 2: a0 = C(4d, 2d) / C(2d, d)^2 = 70 / 36, a1 = d / 2.
  if (std::ceil(r) > d) return 1.0 / ((1.0 / M) * (70.0 / 36.0 - 1.0 / r));
  // Not covered by the paper's simple form: NIST SP 1065 table 5 (white PM).
  return (N + 1) * (N - 2 * m) / (2 * (N - m));
}

namespace {

// The Allan variance's log-log slope mu that noise type alpha gives
// (mu = -alpha - 1; white and flicker phase both near -2).
double SlopeOfType(int alpha) { return alpha >= 1 ? -2.0 : -alpha - 1.0; }

// An identified type whose slope is more than 1 from the curve's own there
// (through the neighbouring factors) is a misidentification: with a few
// hundred blocks the lag-1 autocorrelation can miss by a type, and the
// factors above would inherit it (a flicker-phase type on a white-rate
// floor gives ten times the edf). It takes the type of the curve's slope.
// Only where the curve's slope is itself sure: an edf of at least 200 (10%
// in variance) at the longer neighbour, by the identified type.
void CheckTypesAgainstSlopes(const std::vector<size_t>& by_m, const std::vector<AvarPoint>& av,
                             const std::vector<int64_t>& ms, int64_t n_phase, const std::vector<char>& identified,
                             std::vector<int>* ids) {
  std::vector<size_t> usable;
  for (size_t i : by_m)
    if (av[i].clusters >= 1 && av[i].avar > 0) usable.push_back(i);
  for (size_t k = 0; k < usable.size(); ++k) {
    const size_t i = usable[k];
    if (!identified[i]) continue;
    const size_t lo = usable[k > 0 ? k - 1 : k], hi = usable[k + 1 < usable.size() ? k + 1 : k];
    if (lo == hi || GreenhallEdf((*ids)[i], ms[hi], n_phase) < 200) continue;
    const double mu = std::log(av[hi].avar / av[lo].avar) / std::log(av[hi].tau_s / av[lo].tau_s);
    if (std::abs(SlopeOfType((*ids)[i]) - mu) <= 1.0) continue;
    (*ids)[i] = mu < -1.75 ? std::max((*ids)[i], 1) : std::clamp(static_cast<int>(std::lround(-mu - 1.0)), -2, 1);
  }
}

}  // namespace

std::vector<AdevPoint> AllanDeviation(SeriesView phase, double tau0_s,
                                      const std::vector<int64_t>& ms, int threads) {
  // The noise type is identified at factors at least twice apart, from
  // the smallest (every one of an octave or decade set), and checked
  // against the curve's slope (CheckTypesAgainstSlopes); a factor between
  // takes the type of the identified one below it, as a factor too long to
  // identify does. The pass groups, then the identifications, are one list
  // of tasks for the threads.
  std::vector<size_t> by_m(ms.size());
  for (size_t i = 0; i < by_m.size(); ++i) by_m[i] = i;
  std::stable_sort(by_m.begin(), by_m.end(), [&](size_t a, size_t b) { return ms[a] < ms[b]; });
  std::vector<size_t> to_identify;
  for (size_t i : by_m)
    if (to_identify.empty() || ms[i] >= 2 * ms[to_identify.back()]) to_identify.push_back(i);
  std::vector<int> ids(ms.size(), 0);
  std::vector<char> identified(ms.size(), 0);
  AvarPasses passes(phase, tau0_s, ms, std::max(1, threads));
  RunTasks(passes.groups() + to_identify.size(), threads, [&](size_t k) {
    if (k < passes.groups()) {
      passes.Run(k);
    } else {
      const size_t i = to_identify[k - passes.groups()];
      identified[i] = IdentifyNoise(phase, tau0_s, ms[i], &ids[i]);
    }
  });
  const std::vector<AvarPoint>& av = passes.out();
  CheckTypesAgainstSlopes(by_m, av, ms, static_cast<int64_t>(phase.size()), identified, &ids);
  std::vector<int> alpha_at(ms.size(), 0);
  int alpha = 0;  // white FM until identified
  for (size_t i : by_m) {
    if (identified[i]) alpha = ids[i];
    alpha_at[i] = alpha;
  }
  std::vector<AdevPoint> out;
  const int64_t n_phase = static_cast<int64_t>(phase.size());
  const double ci = 0.6826894921370859;
  for (size_t i = 0; i < ms.size(); ++i) {
    if (av[i].clusters < 1) continue;
    AdevPoint p;
    p.tau_s = av[i].tau_s;
    p.m = ms[i];
    p.adev = std::sqrt(av[i].avar);
    p.clusters = av[i].clusters;
    p.alpha = alpha_at[i];
    p.edf = std::max(1.0, GreenhallEdf(p.alpha, ms[i], n_phase));
    const boost::math::chi_squared chi(p.edf);
    const double lo_q = boost::math::quantile(chi, 0.5 * (1 - ci));
    const double hi_q = boost::math::quantile(chi, 1 - 0.5 * (1 - ci));
    p.adev_lo = p.adev * std::sqrt(p.edf / hi_q);
    p.adev_hi = p.adev * std::sqrt(p.edf / lo_q);
    out.push_back(p);
  }
  return out;
}

double AdevUpperAtK(const AdevPoint& p, double k) {
  if (!(p.edf > 0) || !(p.adev > 0)) return 0;
  const double below = 0.5 * std::erfc(k / std::sqrt(2.0));  // Phi(-k)
  return p.adev * std::sqrt(p.edf / boost::math::quantile(boost::math::chi_squared(p.edf), below));
}

}  // namespace gyrocal
