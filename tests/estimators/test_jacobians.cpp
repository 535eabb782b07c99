// The residuals' Jacobians (autodiff through the one model) against central
// differences, at 200 random points each, on every branch: constant and
// moving temperature, both rate signs, g-terms non-zero, a whitening row of
// several bins; the IMU's poses (m/s^2 and counts), turns (with still samples,
// where the quaternion step takes its small-angle branch) and known holds.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "calib/units.h"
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

}  // namespace
}  // namespace gyrocal
