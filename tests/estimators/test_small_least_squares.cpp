// The small bounded Levenberg-Marquardt of the noise-term search
// (estimators/small_least_squares.h) against closed forms: a line, the same
// line with its slope held at a bound, and a curve fitted exactly; the
// parameters' covariance by hand.
#include "estimators/small_least_squares.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "calib/rng.h"

namespace gyrocal {
namespace {

struct Line {
  const std::vector<double>& t;
  const std::vector<double>& y;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    for (size_t i = 0; i < t.size(); ++i) r[i] = y[i] - (q[0] + q[1] * t[i]);
    return true;
  }
};

// Twenty noisy points on 2 - 0.5 t: the normal equations' line.
TEST(SmallLeastSquares, ALineIsTheNormalEquationsOne) {
  Rng rng(5);
  std::vector<double> t, y;
  for (int i = 0; i < 20; ++i) {
    t.push_back(i);
    y.push_back(2.0 - 0.5 * i + 0.1 * rng.Normal());
  }
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  const double n = t.size(), b = (n * sty - st * sy) / (n * stt - st * st), a = (sy - b * st) / n;
  double q[2] = {0, 0};
  const double lo[2] = {-10, -10}, hi[2] = {10, 10};
  const SmallLsqResult r = SolveBounded<2, 32>(Line{t, y}, 20, q, lo, hi);
  ASSERT_TRUE(r.usable);
  EXPECT_NEAR(q[0], a, 1e-8);
  EXPECT_NEAR(q[1], b, 1e-9);
  double cost = 0;
  for (size_t i = 0; i < t.size(); ++i) cost += 0.5 * std::pow(y[i] - a - b * t[i], 2);
  EXPECT_NEAR(r.cost, cost, 1e-12);
}

// The slope held at -0.3 by its bound (the free optimum is -0.5): the
// level is then the mean of y + 0.3 t, the constrained problem's answer.
TEST(SmallLeastSquares, ABoundHoldsTheSlopeAndTheLevelFollows) {
  std::vector<double> t, y;
  for (int i = 0; i < 20; ++i) {
    t.push_back(i);
    y.push_back(2.0 - 0.5 * i + (i % 2 ? 0.05 : -0.05));
  }
  double q[2] = {0, 0};
  const double lo[2] = {-10, -0.3}, hi[2] = {10, 10};
  const SmallLsqResult r = SolveBounded<2, 32>(Line{t, y}, 20, q, lo, hi);
  ASSERT_TRUE(r.usable);
  EXPECT_EQ(q[1], -0.3);
  double level = 0;
  for (size_t i = 0; i < t.size(); ++i) level += y[i] + 0.3 * t[i];
  EXPECT_NEAR(q[0], level / 20, 1e-9);
}

// ln-parameterized power laws as the noise fit has them: avar = e^p0 / tau
// + e^p1 tau, met exactly from a start far off; and a start whose model
// cannot be evaluated is no solution.
struct TwoTerms {
  const std::vector<double>& tau;
  const std::vector<double>& ln_avar;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    for (size_t i = 0; i < tau.size(); ++i) r[i] = ln_avar[i] - log(exp(q[0]) / tau[i] + exp(q[1]) * tau[i]);
    return true;
  }
};

struct Nowhere {
  template <typename T>
  bool operator()(const T*, T* r) const {
    r[0] = T(NAN);
    return true;
  }
};

TEST(SmallLeastSquares, PowerLawsInLnCoefficientsAreMetExactly) {
  std::vector<double> tau, ln_avar;
  for (double t = 0.01; t < 1e4; t *= 2) {
    tau.push_back(t);
    ln_avar.push_back(std::log(0.36 / t + 1e-6 * t));
  }
  double q[2] = {5.0, 5.0};
  const double lo[2] = {-60, -60}, hi[2] = {10, 10};
  const SmallLsqResult r = SolveBounded<2, 64>(TwoTerms{tau, ln_avar}, static_cast<int>(tau.size()), q, lo, hi);
  ASSERT_TRUE(r.usable);
  EXPECT_NEAR(q[0], std::log(0.36), 1e-6);
  EXPECT_NEAR(q[1], std::log(1e-6), 1e-6);
  EXPECT_LT(r.cost, 1e-12);

  double p[1] = {0};
  const double l1[1] = {-1}, h1[1] = {1};
  EXPECT_FALSE((SolveBounded<1, 4>(Nowhere{}, 1, p, l1, h1).usable));
}

// The line's covariance at its solution: (J'J)^-1 of J = -[1 t], by hand
// [[stt, -st], [-st, n]] / (n stt - st^2).
TEST(SmallLeastSquares, CovarianceOfALineIsTheInverseNormalMatrix) {
  const std::vector<double> t{0, 1, 2, 3, 4}, y{1, 2, 2, 4, 5};
  const double n = 5, st = 10, stt = 30, det = n * stt - st * st;
  const double q[2] = {0.5, 1.0};
  double C[4];
  ASSERT_TRUE((CovarianceAt<2, 8>(Line{t, y}, 5, q, C)));
  EXPECT_NEAR(C[0], stt / det, 1e-14);
  EXPECT_NEAR(C[1], -st / det, 1e-14);
  EXPECT_NEAR(C[2], -st / det, 1e-14);
  EXPECT_NEAR(C[3], n / det, 1e-14);
}

// Two columns that are one: J'J = [[2, 2], [2, 2]] has no inverse; its
// pseudo-inverse, as ceres::Covariance's DENSE_SVD gives it with
// null_space_rank -1, is J'J / 16: every entry 1/8.
TEST(SmallLeastSquares, ARankDeficientJacobianGivesThePseudoInverse) {
  Eigen::MatrixXd J(2, 2), C;
  J << 1, 1, 1, 1;
  ASSERT_TRUE(CovarianceOfJacobian(J, 1e-14, &C));
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(C(i, k), 0.125, 1e-14);
  J(0, 0) = NAN;
  EXPECT_FALSE(CovarianceOfJacobian(J, 1e-14, &C));
}

}  // namespace
}  // namespace gyrocal
