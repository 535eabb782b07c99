#include "estimators/noise_likelihood.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "calib/units.h"
#include "estimators/noise_model.h"
#include "estimators/state_space_whitening.h"

namespace gyrocal {

double RestrictedMinusTwoLogLikelihood(double log_det_S, const Eigen::MatrixXd& Jw, const Eigen::VectorXd& rw,
                                        bool restricted) {
  const Eigen::LLT<Eigen::MatrixXd> info(Jw.transpose() * Jw);
  if (info.info() != Eigen::Success) return INFINITY;
  const Eigen::VectorXd projected = Jw.transpose() * rw;
  const double quad = rw.squaredNorm() - projected.dot(info.solve(projected));
  if (!restricted) return log_det_S + quad;
  double log_det = log_det_S;
  const Eigen::MatrixXd Li = info.matrixL();
  for (Eigen::Index i = 0; i < Li.rows(); ++i) log_det += 2 * std::log(Li(i, i));
  return log_det + quad;
}

namespace {

// W J, W r and log det S through whichever whitening c has.
void Whiten(const BinCovariance& c, const Eigen::MatrixXd& J, const Eigen::VectorXd& r, Eigen::MatrixXd* Jw,
            Eigen::VectorXd* rw, double* log_det) {
  if (c.structural) {
    *Jw = c.structural->Apply(J);
    *rw = c.structural->Apply(r);
    *log_det = c.structural->LogDeterminant();
    return;
  }
  if (c.diagonal()) {
    const Eigen::VectorXd w = c.diag.cwiseSqrt().cwiseInverse();
    *Jw = w.asDiagonal() * J;
    *rw = w.cwiseProduct(r);
    *log_det = c.diag.array().log().sum();
    return;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(c.full);
  const Eigen::MatrixXd L = llt.matrixL();
  *log_det = 0;
  for (Eigen::Index i = 0; i < L.rows(); ++i) *log_det += 2 * std::log(L(i, i));
  *Jw = llt.matrixL().solve(J);
  *rw = llt.matrixL().solve(r);
}

// -2 l of the residuals r (Jacobian J) under the bins' covariance c.
double MinusTwoLogLikelihood(const BinCovariance& c, const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                             bool restricted) {
  Eigen::MatrixXd Jw;
  Eigen::VectorXd rw;
  double log_det = 0;
  Whiten(c, J, r, &Jw, &rw, &log_det);
  return RestrictedMinusTwoLogLikelihood(log_det, Jw, rw, restricted);
}

}  // namespace

// The bins' covariance as a function of one term's value v, the others
// held: S(v) = S(0) + (v / v1)^2 (S(v1) - S(0)), since each term's
// covariance is linear in its square (noise_model.h); built twice instead
// of at every v. Past kMaxDenseBins (the state-space form) it is built at
// each v.
class CovarianceInOneTerm {
 public:
  CovarianceInOneTerm(const std::vector<Bin>& bins, const NoiseTerms& held, NoiseIndex term, double v1,
                      const std::vector<std::string>& station_ids)
      : bins_(bins), held_(held), term_(term), v1_(v1), ids_(station_ids) {
    at_zero_ = Build(0.0);
    if (static_cast<int>(bins.size()) > kMaxDenseBins) return;
    const BinCovariance at_v1 = Build(v1);
    dense_zero_ = at_zero_.diagonal() ? Eigen::MatrixXd(at_zero_.diag.asDiagonal()) : at_zero_.full;
    per_square_ = (at_v1.diagonal() ? Eigen::MatrixXd(at_v1.diag.asDiagonal()) : at_v1.full) - dense_zero_;
  }
  BinCovariance At(double v) const {
    if (v == 0) return at_zero_;
    if (per_square_.size() == 0) return Build(v);
    BinCovariance c;
    const double x = v / v1_;
    c.full = dense_zero_ + (x * x) * per_square_;
    c.diag = c.full.diagonal();
    return c;
  }

 private:
  BinCovariance Build(double v) const {
    NoiseTerms t = held_;
    t[term_] = v;
    return CovarianceOfBins(bins_, t, ids_);
  }
  const std::vector<Bin>& bins_;
  const NoiseTerms held_;
  const NoiseIndex term_;
  const double v1_;
  const std::vector<std::string>& ids_;
  BinCovariance at_zero_;
  Eigen::MatrixXd dense_zero_, per_square_;
};

ResidualNoiseTerm CorrelatedTermOfResiduals(const std::vector<Bin>& bins, const NoiseTerms& held, NoiseIndex term,
                                            const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                            const std::vector<std::string>& station_ids, bool restricted) {
  // The scale of the term: the residuals' rms. A grid of half decades over
  // six decades below it and one above (the likelihood can be flat, and is
  // not always unimodal in log v), then a golden-section search about the
  // best.
  const double scale = std::sqrt(r.squaredNorm() / std::max<Eigen::Index>(r.size(), 1)) + 1e-12;
  const CovarianceInOneTerm covariance(bins, held, term, scale, station_ids);
  auto minus_two_l = [&](double v) { return MinusTwoLogLikelihood(covariance.At(v), J, r, restricted); };
  const double lo_u = std::log(scale * 1e-6), step = std::log(10.0) / 2;
  const double at_zero = minus_two_l(0.0);
  double best = at_zero, best_u = lo_u;
  bool found = false;
  for (int g = 0; g <= 14; ++g) {
    const double v = minus_two_l(std::exp(lo_u + g * step));
    if (v < best) {
      best = v;
      best_u = lo_u + g * step;
      found = true;
    }
  }
  ResidualNoiseTerm out;
  out.minus_two_l = at_zero;
  if (!found) return out;
  double a = best_u - step, b = best_u + step;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 20; ++it) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    if (minus_two_l(std::exp(c)) < minus_two_l(std::exp(d)))
      b = d;
    else
      a = c;
  }
  out.best = std::exp(0.5 * (a + b));
  const double at_best = minus_two_l(out.best);
  out.gain = at_zero - at_best;
  out.minus_two_l = at_best;
  // The upper end of the 68% likelihood interval (-2 l one above its
  // minimum): the plug-in value of a few dozen bins is uncertain by tens of
  // percent, and a sigma resting on a low draw of it would be too small.
  const double target = at_best + 1.0;
  double lo = out.best, hi = out.best;
  while (minus_two_l(hi * 2) < target && hi < 1e3 * scale) hi *= 2;
  hi *= 2;
  for (int it = 0; it < 30; ++it) {
    const double mid = std::sqrt(lo * hi);
    (minus_two_l(mid) < target ? lo : hi) = mid;
  }
  out.upper = std::sqrt(lo * hi);
  return out;
}

std::optional<NoiseTerms> HeldForResidualSearch(const std::vector<Bin>& bins, double sample_rate_hz,
                                                const std::optional<NoiseTerms>& given) {
  NoiseTerms terms = given.value_or(NoiseTerms{});
  if (!given) terms[kN_deg_rt_h] = WhiteNoiseOfBins_deg_rt_h(bins, sample_rate_hz);
  if (!(terms[kN_deg_rt_h] > 0) || (terms[kB_deg_h] > 0 && terms[kK_deg_h_rt_h] > 0)) return std::nullopt;
  return terms;
}

double WhiteNoiseOfBins_deg_rt_h(const std::vector<Bin>& bins, double sample_rate_hz) {
  std::vector<double> n;
  for (const Bin& b : bins)
    if (b.sample_var_deg_h2 > 0) n.push_back(std::sqrt(b.sample_var_deg_h2 / sample_rate_hz) / 60.0);
  if (n.empty()) return 0.0;
  std::nth_element(n.begin(), n.begin() + static_cast<std::ptrdiff_t>(n.size() / 2), n.end());
  return n[n.size() / 2];
}

std::optional<double> TermTheBinsScatterAllows(const std::vector<Bin>& bins, double sample_rate_hz,
                                               NoiseIndex term) {
  if (term != kB_deg_h && term != kK_deg_h_rt_h) return std::nullopt;
  std::vector<double> limits;
  for (const Bin& b : bins) {
    const double T_s = static_cast<double>(b.samples) / sample_rate_hz, log_span = std::log(sample_rate_hz * T_s / 4);
    if (!(b.sample_var_deg_h2 > 0) || b.samples < 100 || !(log_span > 1)) continue;
    limits.push_back(term == kB_deg_h ? std::sqrt(units::kPi * b.sample_var_deg_h2 / log_span)
                                      : std::sqrt(6 * b.sample_var_deg_h2 / (T_s / units::kSecondsPerHour)));
  }
  if (limits.empty()) return std::nullopt;
  std::nth_element(limits.begin(), limits.begin() + static_cast<std::ptrdiff_t>(limits.size() / 2), limits.end());
  return limits[limits.size() / 2];
}

}  // namespace gyrocal
