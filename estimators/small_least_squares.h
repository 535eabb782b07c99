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

// Minimises 0.5 |r(q)|^2 over lo <= q <= hi (q is started inside, clamped).
// f(const T* q, T* r) fills `residuals` (at most kMaxResiduals) values for
// T = double and T = ceres::Jet<double, N>; returning false or a non-finite
// value rejects that point.
template <int N, int kMaxResiduals, typename F>
SmallLsqResult SolveBounded(const F& f, int residuals, double* q, const double* lo, const double* hi,
                            const SmallLsqOptions& o = {}) {
  using Jet = ceres::Jet<double, N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  // J'J, J'r and the cost at x; false where f fails there.
  const auto linearize = [&](const Vec& x, Mat* a, Vec* g, double* cost) {
    std::array<Jet, N> xj;
    for (int k = 0; k < N; ++k) xj[k] = Jet(x[k], k);
    std::array<Jet, kMaxResiduals> r;
    if (!f(xj.data(), r.data())) return false;
    a->setZero();
    g->setZero();
    *cost = 0;
    for (int i = 0; i < residuals; ++i) {
      a->noalias() += r[i].v * r[i].v.transpose();
      *g += r[i].a * r[i].v;
      *cost += 0.5 * r[i].a * r[i].a;
    }
    return std::isfinite(*cost) && a->allFinite();
  };
  const auto cost_at = [&](const Vec& x, double* cost) {
    std::array<double, kMaxResiduals> r;
    if (!f(x.data(), r.data())) return false;
    *cost = 0;
    for (int i = 0; i < residuals; ++i) *cost += 0.5 * r[i] * r[i];
    return std::isfinite(*cost);
  };
  const auto clamp = [&](Vec x) {
    for (int k = 0; k < N; ++k) x[k] = std::min(std::max(x[k], lo[k]), hi[k]);
    return x;
  };
  SmallLsqResult out;
  Vec x = clamp(Eigen::Map<const Vec>(q)), g;
  Mat a;
  double cost = 0;
  if (!linearize(x, &a, &g, &cost)) return out;
  out.usable = true;
  double radius = 1e4, grow = 2;  // Ceres's initial trust region and its growth on a rejected step
  for (; out.iterations < o.max_iterations; ++out.iterations) {
    // A bound the descent pushes against holds its parameter: the step is
    // that of the others alone (each moved with the held ones fixed, not as
    // if they moved too), then kept inside the box.
    Vec inside = g;
    Mat damped = a + Mat(a.diagonal().cwiseMax(1e-6).cwiseMin(1e32).asDiagonal()) / radius;
    for (int k = 0; k < N; ++k) {
      if (!((x[k] <= lo[k] && g[k] > 0) || (x[k] >= hi[k] && g[k] < 0))) continue;
      inside[k] = 0;
      damped.row(k).setZero();
      damped.col(k).setZero();
      damped(k, k) = 1;
    }
    if (inside.cwiseAbs().maxCoeff() <= o.gradient_tolerance) break;
    const Vec step = clamp(x - damped.ldlt().solve(inside)) - x;
    if (step.norm() <= (x.norm() + o.parameter_tolerance) * o.parameter_tolerance) break;
    const double predicted = -(g.dot(step) + 0.5 * step.dot(a * step));
    double trial = 0;
    const bool evaluated = step.allFinite() && cost_at(x + step, &trial);
    const double ratio = evaluated && predicted > 0 ? (cost - trial) / predicted : -1;
    if (ratio < 1e-3) {  // rejected: a smaller region
      radius /= grow;
      grow *= 2;
      if (radius < 1e-32) break;
      continue;
    }
    radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2 * ratio - 1, 3)));
    grow = 2;
    const double decrease = cost - trial;
    const Vec next = x + step;
    Mat a_next;
    Vec g_next;
    double c_next = 0;
    if (!linearize(next, &a_next, &g_next, &c_next)) break;
    x = next;
    a = a_next;
    g = g_next;
    cost = c_next;
    if (decrease <= o.function_tolerance * (cost + decrease)) break;
  }
  for (int k = 0; k < N; ++k) q[k] = x[k];
  out.cost = cost;
  return out;
}

}  // namespace gyrocal
