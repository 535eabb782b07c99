// small_least_squares.h: Levenberg-Marquardt for a handful of bounded
// parameters and a few dozen residuals, the derivatives by ceres::Jet.
//
// The noise-term search solves a few hundred such problems for one Allan
// curve; at this size the general solver's set-up and bookkeeping cost
// several times the iterations themselves. This one allocates nothing. Its
// steps are Ceres's (the Levenberg-Marquardt trust region, the diagonal of
// J'J as the scaling, the step projected onto the bounds) and so are its
// stopping rules and their default tolerances; a parameter at a bound the
// descent pushes against is held there while the others take their step.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

namespace gyrocal {

struct SmallLsqOptions {
  int max_iterations = 200;
  double function_tolerance = 1e-6;   // relative decrease of the cost that ends it
  double gradient_tolerance = 1e-10;  // max-norm of the gradient within the bounds
  double parameter_tolerance = 1e-8;  // step, relative to the parameters
};

struct SmallLsqResult {
  double cost = 0;      // 0.5 |r|^2 at the solution
  bool usable = false;  // false: the start could not be evaluated
  int iterations = 0;
};

namespace small_lsq_detail {

// The problem's pieces, each a verb: linearize at a point, cost at a
// point, keep a point in the box, and the step from a point.
template <int N, int kMaxResiduals, typename F>
class Bounded {
 public:
  using Jet = ceres::Jet<double, N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  struct Linear {  // J'J, J'r and the cost at a point
    Mat a;
    Vec g;
    double cost = 0;
  };

  Bounded(const F& f, int residuals, const double* lo, const double* hi)
      : f_(f), residuals_(residuals), lo_(lo), hi_(hi) {}

  // False where f fails at x, or gives a value that is not finite.
  bool Linearize(const Vec& x, Linear* l) const {
    std::array<Jet, N> xj;
    for (int k = 0; k < N; ++k) xj[k] = Jet(x[k], k);
    std::array<Jet, kMaxResiduals> r;
    if (!f_(xj.data(), r.data())) return false;
    l->a.setZero();
    l->g.setZero();
    l->cost = 0;
    for (int i = 0; i < residuals_; ++i) {
      l->a.noalias() += r[i].v * r[i].v.transpose();
      l->g += r[i].a * r[i].v;
      l->cost += 0.5 * r[i].a * r[i].a;
    }
    return std::isfinite(l->cost) && l->a.allFinite();
  }

  bool CostAt(const Vec& x, double* cost) const {
    std::array<double, kMaxResiduals> r;
    if (!f_(x.data(), r.data())) return false;
    *cost = 0;
    for (int i = 0; i < residuals_; ++i) *cost += 0.5 * r[i] * r[i];
    return std::isfinite(*cost);
  }

  Vec Clamp(Vec x) const {
    for (int k = 0; k < N; ++k) x[k] = std::min(std::max(x[k], lo_[k]), hi_[k]);
    return x;
  }

  // The Levenberg-Marquardt step from x within the trust region `radius`,
  // kept inside the box. A bound the descent pushes against holds its
  // parameter: the step is that of the others alone (each moved with the
  // held ones fixed, not as if they moved too). Zero when the gradient
  // within the box is below `gradient_tolerance`.
  Vec Step(const Vec& x, const Linear& l, double radius, double gradient_tolerance) const {
    Vec inside = l.g;
    Mat damped = l.a + Mat(l.a.diagonal().cwiseMax(1e-6).cwiseMin(1e32).asDiagonal()) / radius;
    for (int k = 0; k < N; ++k) {
      if (!((x[k] <= lo_[k] && l.g[k] > 0) || (x[k] >= hi_[k] && l.g[k] < 0))) continue;
      inside[k] = 0;
      damped.row(k).setZero();
      damped.col(k).setZero();
      damped(k, k) = 1;
    }
    if (inside.cwiseAbs().maxCoeff() <= gradient_tolerance) return Vec::Zero();
    return Clamp(x - damped.ldlt().solve(inside)) - x;
  }

 private:
  const F& f_;
  const int residuals_;
  const double* lo_;
  const double* hi_;
};

}  // namespace small_lsq_detail

// Minimises 0.5 |r(q)|^2 over lo <= q <= hi (q is started inside, clamped).
// f(const T* q, T* r) fills `residuals` (at most kMaxResiduals) values for
// T = double and T = ceres::Jet<double, N>; returning false or a non-finite
// value rejects that point.
template <int N, int kMaxResiduals, typename F>
SmallLsqResult SolveBounded(const F& f, int residuals, double* q, const double* lo, const double* hi,
                            const SmallLsqOptions& o = {}) {
  using Problem = small_lsq_detail::Bounded<N, kMaxResiduals, F>;
  using Vec = typename Problem::Vec;
  const Problem problem(f, residuals, lo, hi);
  SmallLsqResult out;
  Vec x = problem.Clamp(Eigen::Map<const Vec>(q));
  typename Problem::Linear l;
  if (!problem.Linearize(x, &l)) return out;
  out.usable = true;
  double radius = 1e4, grow = 2;  // Ceres's initial trust region and its growth on a rejected step
  for (; out.iterations < o.max_iterations; ++out.iterations) {
    const Vec step = problem.Step(x, l, radius, o.gradient_tolerance);
    if (step.norm() <= (x.norm() + o.parameter_tolerance) * o.parameter_tolerance) break;
    const double predicted = -(l.g.dot(step) + 0.5 * step.dot(l.a * step));
    double trial = 0;
    const bool evaluated = step.allFinite() && problem.CostAt(x + step, &trial);
    const double ratio = evaluated && predicted > 0 ? (l.cost - trial) / predicted : -1;
    if (ratio < 1e-3) {  // rejected: a smaller region
      radius /= grow;
      grow *= 2;
      if (radius < 1e-32) break;
      continue;
    }
    radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2 * ratio - 1, 3)));
    grow = 2;
    const double before = l.cost;
    typename Problem::Linear next;
    if (!problem.Linearize(x + step, &next)) break;
    x += step;
    l = next;
    if (before - l.cost <= o.function_tolerance * before) break;
  }
  for (int k = 0; k < N; ++k) q[k] = x[k];
  out.cost = l.cost;
  return out;
}

// (J'J)^-1 as the pseudo-inverse from the singular values of J, those below
// sqrt(min_reciprocal_condition) of the largest dropped: ceres::Covariance's
// DENSE_SVD with null_space_rank -1. False for a J that is not finite.
bool CovarianceOfJacobian(const Eigen::MatrixXd& J, double min_reciprocal_condition, Eigen::MatrixXd* C);

// The parameters' covariance at q (N x N, row-major in C), that of the
// residuals' Jacobian there (CovarianceOfJacobian). False where f fails at q.
template <int N, int kMaxResiduals, typename F>
bool CovarianceAt(const F& f, int residuals, const double* q, double* C, double min_reciprocal_condition = 1e-14) {
  using Jet = ceres::Jet<double, N>;
  std::array<Jet, N> qj;
  for (int k = 0; k < N; ++k) qj[k] = Jet(q[k], k);
  std::array<Jet, kMaxResiduals> r;
  if (!f(qj.data(), r.data())) return false;
  Eigen::MatrixXd J(residuals, N);
  for (int i = 0; i < residuals; ++i) J.row(i) = r[i].v.transpose();
  Eigen::MatrixXd covariance;
  if (!CovarianceOfJacobian(J, min_reciprocal_condition, &covariance)) return false;
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) C[i * N + k] = covariance(i, k);
  return true;
}

}  // namespace gyrocal
