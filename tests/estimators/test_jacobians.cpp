// The residuals' Jacobians (autodiff through the one model) against central
// differences, at 200 random points each, on every branch: constant and
// moving temperature, both rate signs, g-terms non-zero, a whitening row of
// several bins; the IMU's poses (m/s^2 and counts), turns (with still samples,
// where the quaternion step takes its small-angle branch) and known holds;
// the noise fit's log-Allan residuals with each term in use (Q, N, B, K, R,
// the sensor filter's mark on N, B rolled off at f0, a Gauss-Markov term),
// through every branch of the Markov and roll-off variances.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>

#include "calib/units.h"
#include "estimators/allan_term_fit.h"
#include "estimators/imu_residuals.h"
#include "estimators/residuals.h"
#include "jacobian_check.h"

namespace gyrocal {
namespace {

using testing::Block;
using testing::JacobianMatchesCentralDifferences;

constexpr int kPoints = 200;

struct Draw {
  std::mt19937_64 gen;
  explicit Draw(uint64_t seed) : gen(seed) {}
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  Eigen::Vector3d Direction() {
    std::normal_distribution<double> n;
    Eigen::Vector3d v(n(gen), n(gen), n(gen));
    return v.normalized();
  }
};

// The checker itself: a residual whose stated Jacobian is 1e-4 off in one
// entry must be caught, and the right one passed.
class Product : public ceres::SizedCostFunction<1, 2> {
 public:
  explicit Product(double error) : error_(error) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    r[0] = p[0][0] * p[0][1];
    if (J && J[0]) J[0][0] = p[0][1], J[0][1] = p[0][0] * (1 + error_);
    return true;
  }

 private:
  double error_;
};

TEST(JacobianCheck, CatchesAJacobianOneInTenThousandOff) {
  const Block x{{3.0, -2.0}, {1.0, 1.0}};
  EXPECT_TRUE(JacobianMatchesCentralDifferences(Product(0.0), {x}));
  EXPECT_FALSE(JacobianMatchesCentralDifferences(Product(1e-4), {x}));
}

// ---- the bins' whitened residual ----

struct BinPoint {
  ModelBlocks b;
  std::vector<Bin> bins;
  bool moving = false, negative = false;
};

BinPoint DrawBinPoint(Draw* d, int trial) {
  BinPoint p;
  const double sf[kSfSize] = {d->U(-3e3, 3e3), d->U(-300, 300), d->U(-100, 100), d->U(-100, 100), d->U(-50, 50)};
  std::copy(sf, sf + kSfSize, p.b.sf);
  p.b.bias[kBias_deg_h] = d->U(-50, 50);
  p.b.bias[kBiasT1_deg_h_per_C] = d->U(-1, 1);
  p.b.bias[kBiasT2_deg_h_per_C2] = d->U(-0.01, 0.01);
  p.b.bias[kBiasTdot_deg_h_per_C_min] = d->U(-1, 1);
  for (int j = 0; j < kNumGTerms; ++j) p.b.bias[kG_IRX_deg_h_per_g + j] = d->U(-10, 10);
  for (int j = 0; j < kNumGGTerms; ++j) p.b.bias[kGG_XX_deg_h_per_g2 + j] = d->U(-1, 1);
  p.b.mis[kThetaX_rad] = d->U(-5e-3, 5e-3);
  p.b.mis[kThetaY_rad] = d->U(-5e-3, 5e-3);
  // The branches in turn: temperature constant or moving, rate up or down.
  p.moving = trial % 2 == 1;
  p.negative = (trial / 2) % 2 == 1;
  const int n = 1 + trial % 4;  // a whitening row over up to four bins
  for (int k = 0; k < n; ++k) {
    Bin bin;
    const double size = std::pow(10.0, d->U(1, 6.2)) * (p.negative ? -1 : 1);
    bin.omega_RA_deg_h = size * Eigen::Vector3d(d->U(-0.2, 0.2), d->U(-0.2, 0.2), 1.0);
    bin.f_RA_g = d->U(0, 1.5) * d->Direction();
    const Eigen::Vector3d& f = bin.f_RA_g;
    bin.ff_RA_g2 = {f(0) * f(0) + 0.01, f(1) * f(1) + 0.01, f(2) * f(2) + 0.01, f(0) * f(1), f(0) * f(2), f(1) * f(2)};
    bin.temp_mean_C = 25 + d->U(-65, 45);
    bin.temp_spread_C = p.moving ? d->U(0.1, 5) : 0.0;
    bin.dTdt_C_per_min = p.moving ? d->U(-2, 2) : 0.0;
    bin.mean_output_deg_h = size + d->U(-100, 100);
    p.bins.push_back(bin);
  }
  return p;
}

TEST(Jacobian, WhitenedBinResidualAtRandomPointsOnEveryBranch) {
  Draw d(20261223);
  int branches[2][2] = {};
  for (int trial = 0; trial < kPoints; ++trial) {
    const BinPoint p = DrawBinPoint(&d, trial);
    std::vector<WhitenedBinResidual::Term> terms;
    for (const Bin& bin : p.bins) terms.push_back({&bin, d.U(-3, 3)});
    std::unique_ptr<ceres::CostFunction> cost(WhitenedBinResidual::Create(terms, 25.0, units::DegSToDegH(500)));
    Block sf{{p.b.sf, p.b.sf + kSfSize}, {100, 10, 10, 10, 1}};
    Block bias{{p.b.bias, p.b.bias + kBiasSize}, std::vector<double>(kBiasSize, 0.1)};
    Block mis{{p.b.mis, p.b.mis + kMisSize}, {1e-3, 1e-3}};
    ASSERT_TRUE(JacobianMatchesCentralDifferences(*cost, {sf, bias, mis})) << "trial " << trial;
    ++branches[p.moving][p.negative];
  }
  for (auto& row : branches)
    for (int n : row) EXPECT_EQ(n, kPoints / 4);
}

// ---- the IMU: poses, turns, known holds ----

// Accelerometer parameters in m/s^2 (scale near 1) or in counts (near 400
// per m/s^2 about a zero of 2^15), with misalignments of a few mrad.
std::vector<double> DrawAccel(Draw* d, bool counts) {
  const double k = counts ? 400 : 1, zero = counts ? 32768 : 0;
  std::vector<double> p(kAccelParams);
  for (int i = 0; i < 3; ++i) p[i] = k * d->U(0.95, 1.05), p[3 + i] = zero + k * d->U(-0.3, 0.3);
  for (int i = 6; i < 9; ++i) p[i] = d->U(-5e-3, 5e-3);
  return p;
}

std::vector<double> AccelTypical(const std::vector<double>& p) {
  const double k = std::abs(p[0]);
  return {1e-3 * k, 1e-3 * k, 1e-3 * k, 1e-2 * k, 1e-2 * k, 1e-2 * k, 1e-3, 1e-3, 1e-3};
}

TEST(Jacobian, PoseGravityResidualAtRandomPoints) {
  Draw d(515);
  for (int trial = 0; trial < kPoints; ++trial) {
    const std::vector<double> p = DrawAccel(&d, trial % 2 == 1);
    const Eigen::Vector3d f = 9.80665 * d.Direction();
    const Eigen::Vector3d raw = AccelRaw(p.data(), f) + Eigen::Vector3d::Constant(1e-3 * p[0] * d.U(-1, 1));
    ceres::AutoDiffCostFunction<imu_detail::PoseGravityResidual, 1, kAccelParams> cost(
        new imu_detail::PoseGravityResidual{raw, 9.80665});
    ASSERT_TRUE(JacobianMatchesCentralDifferences(cost, {Block{p, AccelTypical(p)}})) << "trial " << trial;
  }
}

TEST(Jacobian, KnownHoldResidualAtRandomPoints) {
  Draw d(516);
  const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitX(),  Eigen::Vector3d::UnitY(),  Eigen::Vector3d::UnitZ(),
                                   -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()};
  for (int trial = 0; trial < kPoints; ++trial) {
    const std::vector<double> p = DrawAccel(&d, trial % 2 == 1);
    const std::vector<double> r = {d.U(-0.05, 0.05), d.U(-0.05, 0.05), d.U(-0.05, 0.05)};
    const Eigen::Vector3d up = axes[trial % 6];
    const Eigen::Vector3d raw = AccelRaw(p.data(), Eigen::Vector3d(9.8 * up)) +
                                Eigen::Vector3d(d.U(-1, 1), d.U(-1, 1), d.U(-1, 1)) * 1e-2 * p[0];
    ceres::AutoDiffCostFunction<imu_detail::KnownHoldResidual, 3, kAccelParams, 3> cost(
        new imu_detail::KnownHoldResidual{raw, up, 9.8, p[0]});
    ASSERT_TRUE(JacobianMatchesCentralDifferences(cost, {Block{p, AccelTypical(p)}, Block{r, {1e-3, 1e-3, 1e-3}}}))
        << "trial " << trial;
  }
}

// A turn sampled at 100 Hz about a random axis: still samples first and last
// (the quaternion step's small-angle branch, exactly zero and barely moving),
// a rate of up to 200 deg/s between.
imu_detail::RotationData DrawTurn(Draw* d) {
  imu_detail::RotationData t;
  const Eigen::Vector3d axis = d->Direction();
  const double peak_deg_h = units::DegSToDegH(d->U(20, 200));
  const int n = 60;
  for (int k = 0; k <= n; ++k) {
    const double s = std::sin(units::kPi * std::clamp((k - 10) / 40.0, 0.0, 1.0));
    const Eigen::Vector3d drift(d->U(-50, 50), d->U(-50, 50), d->U(-50, 50));
    // Still: the raw output equals the drift (a zero rate), or is 1e-3 deg/h off it.
    const double creep = k < 5 ? 0.0 : k < 10 ? 1e-3 : 0.0;
    t.raw_deg_h.push_back(drift + axis * (peak_deg_h * s * s + creep));
    t.drift_deg_h.push_back(drift);
    if (k < n) t.dt_s.push_back(0.01);
  }
  t.up_from = d->Direction();
  t.up_to = d->Direction();
  return t;
}

TEST(Jacobian, RotationResidualAtRandomPointsWithStillSamples) {
  Draw d(36);
  for (int trial = 0; trial < kPoints; ++trial) {
    const imu_detail::RotationData turn = DrawTurn(&d);
    std::vector<double> g(kGyroParams);
    std::vector<double> typical(kGyroParams);
    for (int i = 0; i < 3; ++i) {
      g[3 * i] = d.U(-5e3, 5e3), typical[3 * i] = 100;
      g[3 * i + 1] = d.U(-5e-3, 5e-3), g[3 * i + 2] = d.U(-5e-3, 5e-3);
      typical[3 * i + 1] = typical[3 * i + 2] = 1e-3;
    }
    ceres::AutoDiffCostFunction<imu_detail::RotationResidual, 3, kGyroParams> cost(
        new imu_detail::RotationResidual{&turn});
    ASSERT_TRUE(JacobianMatchesCentralDifferences(cost, {Block{g, typical}})) << "trial " << trial;
  }
}

// ---- the noise fit's log-Allan residuals ----

namespace nf = noise_fit_detail;

// One candidate of the noise fit on a random Allan curve: octave taus from
// tau0 over 12 to 24 octaves (but for a band of a Markov term's, below),
// edf falling with tau, correlated neighbours
// (rho = e^(-a |i - j|), positive definite), now and then a model error;
// the candidate's terms and ln coefficients drawn near the data, T_f, f0
// and T_c inside the fit's bounds (Clamp).
// `kind` names the term that is surely in use (the branch under test); the
// other power-law terms, the filter's T_f, B's roll-off and the Markov term
// are each in use by chance, the filter and roll-off also without the term
// they bend (which the residual then ignores).
enum AllanKind { kWithQ, kWithN, kWithB, kWithK, kWithR, kWithFilterOnN, kWithRolledOffB, kWithMarkov, kAllanKinds };
static_assert(int{kWithQ} == int{kQ_arcsec} && int{kWithR} == int{kR_deg_h2}, "a power-law kind is its term's index");
struct AllanCandidate {
  std::vector<AdevPoint> pts;
  std::vector<double> avar;
  std::unique_ptr<nf::Points> points;
  nf::Fit fit;
};

AllanCandidate DrawAllanCandidate(Draw* d, AllanKind kind) {
  AllanCandidate c;
  const int n = 12 + static_cast<int>(d->U(0, 13));
  const double tau0_s = std::pow(10.0, d->U(-3, 0));
  std::vector<double> tau;
  for (int i = 0; i < n; ++i) tau.push_back(tau0_s * std::pow(2.0, i));
  nf::Fit& f = c.fit;
  for (int k = 0; k < nf::kPowerTerms; ++k) {
    f.on[k] = k == kind || d->U(0, 1) < 0.5;
    // Each term near the data at a random tau of the curve.
    const double at_s = tau[static_cast<size_t>(d->U(0, n))];
    f.p[k] = std::log(std::pow(10.0, d->U(-4, 2)) / std::pow(at_s, k - 2));
  }
  f.on[kN_deg_rt_h] = f.on[kN_deg_rt_h] || kind == kWithFilterOnN;
  f.on[kB_deg_h] = f.on[kB_deg_h] || kind == kWithRolledOffB;
  // The filter's mark at most half the white term at the shortest tau (Clamp's bounds).
  f.on[nf::kFilterT] = kind == kWithFilterOnN || d->U(0, 1) < 0.25;
  f.p[nf::kFilterT] = d->U(-0.5, 0.5) * tau0_s;
  // f0 from the fastest process's T_min between half the second tau and a
  // fifth of the third from the end, so the roll-off's R = tau / T_min runs
  // through its series (R <= 1), its panels and its tail (R > 40).
  f.on[nf::kBCutoff] = kind == kWithRolledOffB || d->U(0, 1) < 0.25;
  const double t_min_s = std::exp(d->U(std::log(0.5 * tau[1]), std::log(0.2 * tau[n - 3])));
  f.p[nf::kBCutoff] = std::log(1 / (2 * units::kPi * t_min_s));
  // T_c between the second tau and the second last's Allan peak: tau / T_c
  // runs through MarkovAvarT's series (below 0.5), its exponentials and its
  // tail (above 40).
  f.on[nf::kMarkovVar] = f.on[nf::kMarkovTc] = kind == kWithMarkov || d->U(0, 1) < 0.25;
  f.p[nf::kMarkovVar] = std::log(std::pow(10.0, d->U(-4, 2)));
  f.p[nf::kMarkovTc] = d->U(std::log(tau[1]), std::log(tau[n - 2] / kMarkovAllanPeakTauOverTc));
  const double edf0 = std::pow(10.0, d->U(3, 5));
  for (int i = 0; i < n; ++i) {
    AdevPoint p;
    p.tau_s = tau[i];
    p.edf = std::max(1.1, edf0 * std::pow(2.0, -i) * d->U(0.5, 1.5));
    c.pts.push_back(p);
    c.avar.push_back(std::pow(10.0, d->U(-4, 2)));
  }
  const int kept = static_cast<int>(c.pts.size());
  const double a = d->U(0.3, 2.0);
  Eigen::MatrixXd rho(kept, kept);
  for (int i = 0; i < kept; ++i)
    for (int j = 0; j < kept; ++j) rho(i, j) = std::exp(-a * std::abs(i - j));
  c.points = std::make_unique<nf::Points>(c.pts, c.avar, rho, d->U(0, 1) < 0.3 ? d->U(0, 0.01) : 0.0);
  return c;
}

// A step of 1e-3 in every ln coefficient; T_f in steps of 1e-4 of the shortest tau.
std::vector<double> AllanTypical(const AllanCandidate& c, const std::vector<int>& index) {
  std::vector<double> typical;
  for (int k : index) typical.push_back(k == nf::kFilterT ? 0.1 * c.pts.front().tau_s : 1.0);
  return typical;
}

// Counts, over a candidate's taus, the branches the Markov and roll-off
// variances take: [0] series, [1] exponentials or panels, [2] tail.
void CountAllanBranches(const AllanCandidate& c, std::array<int, 3>* markov, std::array<int, 3>* rolloff) {
  const nf::Fit& f = c.fit;
  for (double tau_s : c.points->tau) {
    if (f.on[nf::kMarkovVar]) {
      const double r = tau_s / std::exp(f.p[nf::kMarkovTc]);
      ++(*markov)[r < 1e-3 ? 0 : r > 40 ? 2 : 1];
    }
    if (f.on[nf::kBCutoff] && f.on[kB_deg_h]) {
      const double R = 2 * units::kPi * std::exp(f.p[nf::kBCutoff]) * tau_s;
      ++(*rolloff)[R <= 1 ? 0 : R > 40 ? 2 : 1];
    }
  }
}

TEST(Jacobian, LogAvarResidualsAtRandomPointsOnEveryBranch) {
  Draw d(952);
  std::array<int, kAllanKinds> kinds{};
  std::array<int, 3> markov{}, rolloff{};
  int filter_without_n = 0, cutoff_without_b = 0;
  for (int trial = 0; trial < kPoints; ++trial) {
    const AllanKind kind = static_cast<AllanKind>(trial % kAllanKinds);
    const AllanCandidate c = DrawAllanCandidate(&d, kind);
    const int n = static_cast<int>(c.pts.size());
    ceres::AutoDiffCostFunction<nf::LogAvarResiduals, ceres::DYNAMIC, nf::kParamCount> cost(
        new nf::LogAvarResiduals(*c.points, c.fit.on), n);
    std::vector<int> every(nf::kParamCount);
    for (int k = 0; k < nf::kParamCount; ++k) every[k] = k;
    const Block p{{c.fit.p.begin(), c.fit.p.end()}, AllanTypical(c, every)};
    ASSERT_TRUE(JacobianMatchesCentralDifferences(cost, {p})) << "trial " << trial;
    ++kinds[kind];
    CountAllanBranches(c, &markov, &rolloff);
    filter_without_n += c.fit.on[nf::kFilterT] && !c.fit.on[kN_deg_rt_h];
    cutoff_without_b += c.fit.on[nf::kBCutoff] && !c.fit.on[kB_deg_h];
  }
  for (int k : kinds) EXPECT_EQ(k, kPoints / kAllanKinds);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(markov[i], 10) << "Markov branch " << i;
    EXPECT_GT(rolloff[i], 10) << "roll-off branch " << i;
  }
  EXPECT_GT(filter_without_n, 0);
  EXPECT_GT(cutoff_without_b, 0);
}

// The residuals as the solver sees them (ActiveResiduals<N>, the fit's
// active parameters alone): against central differences, and equal to the
// active columns of the whole residuals' Jacobian.
template <int N>
::testing::AssertionResult ActiveJacobianMatches(const AllanCandidate& c) {
  const nf::Active active(c.fit);
  if (active.size != N) {
    if constexpr (N > 1) {
      return ActiveJacobianMatches<N - 1>(c);
    } else {
      return ::testing::AssertionFailure() << "no active parameter";
    }
  }
  const int n = static_cast<int>(c.pts.size());
  const nf::LogAvarResiduals whole(*c.points, c.fit.on);
  ceres::AutoDiffCostFunction<nf::ActiveResiduals<N>, ceres::DYNAMIC, N> cost(
      new nf::ActiveResiduals<N>{whole, active, c.fit.p}, n);
  const std::vector<int> index(active.index.begin(), active.index.begin() + N);
  std::vector<double> q;
  for (int k : index) q.push_back(c.fit.p[k]);
  const ::testing::AssertionResult numeric = JacobianMatchesCentralDifferences(cost, {Block{q, AllanTypical(c, index)}});
  if (!numeric) return numeric;
  ceres::AutoDiffCostFunction<nf::LogAvarResiduals, ceres::DYNAMIC, nf::kParamCount> all(
      new nf::LogAvarResiduals(whole), n);
  std::vector<double> r(n), J_r_q(static_cast<size_t>(n) * N), J_r_p(static_cast<size_t>(n) * nf::kParamCount);
  const double* qs[] = {q.data()};
  const double* ps[] = {c.fit.p.data()};
  double* jq[] = {J_r_q.data()};
  double* jp[] = {J_r_p.data()};
  if (!cost.Evaluate(qs, r.data(), jq) || !all.Evaluate(ps, r.data(), jp)) return ::testing::AssertionFailure();
  for (int i = 0; i < n; ++i) {
    double row = 1e-300;
    for (int k = 0; k < nf::kParamCount; ++k) row = std::max(row, std::abs(J_r_p[static_cast<size_t>(i * nf::kParamCount + k)]));
    for (int a = 0; a < N; ++a) {
      const double dq = J_r_q[static_cast<size_t>(i * N + a)];
      const double dp = J_r_p[static_cast<size_t>(i * nf::kParamCount + index[a])];
      if (!(std::abs(dq - dp) <= 1e-12 * row))
        return ::testing::AssertionFailure() << "residual " << i << ", active parameter " << a << " (" << index[a]
                                             << "): " << dq << " against the whole Jacobian's " << dp;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Jacobian, ActiveLogAvarResidualsAtRandomPointsOnEveryBranch) {
  Draw d(1998);
  std::array<int, nf::kParamCount + 1> sizes{};
  for (int trial = 0; trial < kPoints; ++trial) {
    const AllanCandidate c = DrawAllanCandidate(&d, static_cast<AllanKind>(trial % kAllanKinds));
    ASSERT_TRUE(ActiveJacobianMatches<nf::kParamCount>(c)) << "trial " << trial;
    ++sizes[static_cast<size_t>(nf::Active(c.fit).size)];
  }
  // Every count of active parameters the fit instantiates but the largest
  // (all nine at once needs the roll-off and the Markov term together, which
  // no candidate has).
  for (int size = 1; size < nf::kParamCount; ++size) EXPECT_GT(sizes[static_cast<size_t>(size)], 0) << size;
}

}  // namespace
}  // namespace gyrocal
