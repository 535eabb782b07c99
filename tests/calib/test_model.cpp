// The forward model: hand-computed stations, the paper's eq. (27), the exact
// inverse, and the autodiff Jacobian.
#include "calib/model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calib/compensate.h"
#include "calib/frames.h"
#include "calib/kinematics.h"
#include "calib/spec.h"
#include "calib/units.h"
#include "estimators/residuals.h"
#include "io/spec_io.h"

namespace gyrocal {
namespace {

constexpr double kOmegaE_deg_h = 15.04106687606545;  // 7.2921150e-5 rad/s
constexpr double kLat_deg = 30.0;                    // sin = 1/2, cos = sqrt(3)/2

Plan PlanAt(double lat_deg) {
  Plan p;
  p.latitude_deg = lat_deg;
  p.sample_rate_hz = 100;
  return p;
}

Station Mounted(const char* a1, const char* d1, const char* a2, const char* d2, double rate_deg_s = 0) {
  Station st;
  std::string why;
  st.C_L_RA0 = *MountRotation(*CaseAxisFromName(a1), *DirectionInL(d1), *CaseAxisFromName(a2), *DirectionInL(d2),
                              &why);
  st.table_rate_deg_s = rate_deg_s;
  return st;
}

double IdealInput_deg_h(const Station& st, double lat_deg, double t_s = 0.0) {
  const double mis[2] = {0.0, 0.0};
  const Plan plan = PlanAt(lat_deg);
  return InertialInput_deg_h(InputAxis_RA(mis), StationKinematics(plan, st).Omega_RA_deg_h(t_s));
}

TEST(Mounts, IaDirectionsAtLatitude30) {
  // Earth rate in L is Omega_E [0, cos(lat), sin(lat)] (x east, y north, z up).
  const double up = kOmegaE_deg_h * 0.5, north = kOmegaE_deg_h * std::sqrt(3.0) / 2.0;
  EXPECT_NEAR(up, 7.520533438032725, 1e-12);
  EXPECT_NEAR(north, 13.025946014693327, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "up", "IRX", "east"), kLat_deg), 7.520533438032725, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "down", "IRX", "east"), kLat_deg), -7.520533438032725, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "north", "IRX", "east"), kLat_deg), 13.025946014693327, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "south", "IRX", "east"), kLat_deg), -13.025946014693327, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "east", "IRX", "north"), kLat_deg), 0.0, 1e-12);
  EXPECT_NEAR(IdealInput_deg_h(Mounted("IRA", "west", "IRX", "north"), kLat_deg), 0.0, 1e-12);
}

TEST(Mounts, ThirdAxisFollowsRightHandRule) {
  // IRX up, IRY north: IRA = IRX x IRY = up x north = west.
  const Station s1 = Mounted("IRX", "up", "IRY", "north");
  EXPECT_TRUE(s1.C_L_RA0.col(2).isApprox(Eigen::Vector3d(-1, 0, 0)));
  // Order of naming does not matter: IRY north, IRX up is the same mount.
  const Station s2 = Mounted("IRY", "north", "IRX", "up");
  EXPECT_TRUE(s2.C_L_RA0.isApprox(s1.C_L_RA0));
  // IRA up, IRX east: IRY = IRA x IRX = up x east = north.
  const Station s3 = Mounted("IRA", "up", "IRX", "east");
  EXPECT_TRUE(s3.C_L_RA0.col(1).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_NEAR(s3.C_L_RA0.determinant(), 1.0, 1e-15);
}

TEST(Mounts, RejectsParallelAndRepeatedAxes) {
  std::string why;
  EXPECT_FALSE(MountRotation(CaseAxis::kIRA, *DirectionInL("up"), CaseAxis::kIRX, *DirectionInL("down"), &why));
  EXPECT_NE(why.find("not perpendicular"), std::string::npos) << why;
  EXPECT_FALSE(MountRotation(CaseAxis::kIRA, *DirectionInL("up"), CaseAxis::kIRA, *DirectionInL("east"), &why));
  EXPECT_NE(why.find("twice"), std::string::npos) << why;
  EXPECT_FALSE(DirectionInL("sideways"));
}

TEST(Misalignment, IrxUpGivesPlusThetaYTimesRate) {
  // IRX up, IRY north (IRA west), at table angle 0, theta_x = 0:
  //   I = sin(ty) (w + Omega_E sin lat)      ~ +theta_y * w
  const double w_deg_h = units::DegSToDegH(100.0);
  const double mis[2] = {0.0, 1e-3};
  const Station st = Mounted("IRX", "up", "IRY", "north", 100.0);
  const Plan plan = PlanAt(kLat_deg);
  const double input = InertialInput_deg_h(InputAxis_RA(mis), StationKinematics(plan, st).Omega_RA_deg_h(0.0));
  EXPECT_NEAR(input, std::sin(1e-3) * (w_deg_h + 7.520533438032725), 1e-9);
  EXPECT_NEAR(input / w_deg_h, 1e-3, 1e-7);  // small-angle form
}

TEST(Misalignment, IryUpGivesMinusThetaXTimesRate) {
  // IRY up, IRA east (IRX north), theta_y = 0:
  //   I = -sin(tx) (w + Omega_E sin lat)     ~ -theta_x * w
  const double w_deg_h = units::DegSToDegH(100.0);
  const double mis[2] = {2e-3, 0.0};
  const Station st = Mounted("IRY", "up", "IRA", "east", 100.0);
  const Plan plan = PlanAt(kLat_deg);
  const double input = InertialInput_deg_h(InputAxis_RA(mis), StationKinematics(plan, st).Omega_RA_deg_h(0.0));
  EXPECT_NEAR(input, -std::sin(2e-3) * (w_deg_h + 7.520533438032725), 1e-9);
  EXPECT_NEAR(input / w_deg_h, -2e-3, 1e-7);
}

TEST(Misalignment, ExactInputAxisIsUnitAndTrigonometric) {
  const double mis[2] = {0.3, -0.2};  // large angles: the small-angle form would be visibly wrong
  const Eigen::Vector3d a = InputAxis_RA(mis);
  EXPECT_NEAR(a.norm(), 1.0, 1e-15);
  EXPECT_NEAR(a(0), std::sin(-0.2), 1e-15);
  EXPECT_NEAR(a(1), -std::sin(0.3) * std::cos(-0.2), 1e-15);
  EXPECT_NEAR(a(2), std::cos(0.3) * std::cos(-0.2), 1e-15);
}

TEST(Kinematics, TableRotationTurnsEarthRateAboutTheAxis) {
  // IRA north at alpha = 0, table about up at +90 deg/s: after 1 s (alpha =
  // 90 deg, counter-clockwise from above) the case's IRA points west, and
  // the horizontal Earth rate (north) then lies along -IRX... IRA sees 0.
  const Station st = Mounted("IRA", "north", "IRX", "east", 90.0);
  EXPECT_NEAR(IdealInput_deg_h(st, kLat_deg, 0.0), 13.025946014693327, 1e-9);
  EXPECT_NEAR(IdealInput_deg_h(st, kLat_deg, 1.0), 0.0, 1e-9);
  EXPECT_NEAR(IdealInput_deg_h(st, kLat_deg, 2.0), -13.025946014693327, 1e-9);
  // With IRA up the table rate adds to the vertical Earth rate.
  const Station up = Mounted("IRA", "up", "IRX", "east", -10.0);
  EXPECT_NEAR(IdealInput_deg_h(up, kLat_deg, 0.7), -36000.0 + 7.520533438032725, 1e-9);
}

TEST(Kinematics, ExactMeanOverPartialRevolution) {
  const Station st = Mounted("IRA", "north", "IRX", "east", 7.0);
  const Plan plan = PlanAt(-26.18);
  const StationKinematics kin(plan, st);
  const double dt = 0.01;
  const int n = 3217;  // 225 deg: the Earth rate does not average out
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) sum += kin.Omega_RA_deg_h(5.0 + k * dt);
  EXPECT_TRUE(kin.MeanOmega_RA_deg_h(5.0, dt, n).isApprox(sum / n, 1e-12));
}

ModelBlocks TableI() {
  return ReadSpec(std::string(GYROCAL_SOURCE_DIR) + "/data/specs/table1_fog.yaml").Blocks();
}

TEST(Compensation, PaperEquation27OnTableI) {
  // eq. (27): I_hat = (1 + 1e-6 * 2000) * w_out - 6.
  const ModelBlocks b = TableI();
  EXPECT_EQ(b.sf[kEpsK0_ppm], 2000.0);
  EXPECT_EQ(b.bias[kBias_deg_h], 6.0);
  const ModelConditions c;  // at T_ref
  for (double w : {-1.0e6, -3600.0, -6.0, 0.0, 6.0, 15.0, 3600.0, 1.0e6}) {
    const double expected = (1.0 + 2000e-6) * w - 6.0;
    EXPECT_NEAR(CompensateRate_deg_h(b.sf, b.bias, w, c), expected, 1e-12 * std::max(1.0, std::abs(w))) << w;
  }
  // And the forward direction: w_out = (I + 6) / 1.002; a positive eps_K
  // makes the output smaller than the input.
  const double input = 3600.0;
  const double out = OutputFromInput_deg_h(b.sf, b.bias, input, c);
  EXPECT_NEAR(out, (3600.0 + 6.0) / 1.002, 1e-9);
  EXPECT_LT(out - 6.0 / 1.002, input);
}

// The in-memory Compensator on the shipped Table I spec: eq. (27) at T_ref,
// and a bias temperature term taken off at its temperature.
TEST(Compensation, CompensatorOfASpecIsEquation27) {
  Spec spec = ReadSpec(std::string(GYROCAL_SOURCE_DIR) + "/data/specs/table1_fog.yaml");
  const Compensator at_ref(spec);
  for (double w : {-3600.0, 0.0, 15.0, 3600.0})
    EXPECT_NEAR(at_ref.Rate_deg_h(w, spec.T_ref_C, 0.0), (1.0 + 2000e-6) * w - 6.0, 1e-9) << w;
  spec.Param("bias_T1_deg_h_per_C").value = 0.5;
  const Compensator warm(spec);
  // 10 degC above T_ref: the drift is 6 + 0.5 * 10 = 11 deg/h.
  EXPECT_NEAR(warm.Rate_deg_h(3600.0, spec.T_ref_C + 10.0, 0.0), 1.002 * 3600.0 - 11.0, 1e-9);
}

TEST(Compensation, InvertsTheForwardModelOnRandomParameterSets) {
  std::mt19937_64 gen(20261212);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    ModelBlocks b;
    b.sf[kEpsK0_ppm] = 5000 * u(gen);
    b.sf[kEpsKAsym_ppm] = 500 * u(gen);
    b.sf[kEpsKNl2_ppm] = 200 * u(gen);
    b.sf[kEpsKNl3_ppm] = 200 * u(gen);
    b.sf[kEpsKT1_ppm_per_C] = 50 * u(gen);
    b.bias[kBias_deg_h] = 50 * u(gen);
    b.bias[kBiasT1_deg_h_per_C] = u(gen);
    b.bias[kBiasT2_deg_h_per_C2] = 0.05 * u(gen);
    b.bias[kBiasTdot_deg_h_per_C_min] = 5 * u(gen);
    ModelConditions c;
    c.dT_C = 40 * u(gen);
    c.dTdt_C_per_min = 2 * u(gen);
    c.full_scale_deg_h = units::DegSToDegH(500);
    // |I| from 1 deg/h to 1.8e6 deg/h, either sign.
    const double input = (u(gen) < 0 ? -1 : 1) * std::pow(10.0, 6.25 * (0.5 * u(gen) + 0.5));
    const double w = OutputFromInput_deg_h(b.sf, b.bias, input, c);
    const double back = CompensateRate_deg_h(b.sf, b.bias, w, c);
    const double scale = std::max({std::abs(input), std::abs(Drift_deg_h(b.bias, c)), 1.0});
    ASSERT_NEAR(back, input, 1e-12 * scale) << "trial " << trial;
  }
}

TEST(Jacobian, AutodiffMatchesCentralDifferences) {
  ModelBlocks b;
  const double sf[kSfSize] = {2000, 120, -40, 25, 3.5};
  const double bias[kBiasSize] = {6, 0.02, -0.001, 0.4};
  const double mis[kMisSize] = {5e-3, -5e-3};
  std::copy(sf, sf + kSfSize, b.sf);
  std::copy(bias, bias + kBiasSize, b.bias);
  std::copy(mis, mis + kMisSize, b.mis);
  ModelConditions c{12.0, 0.7, units::DegSToDegH(400)};
  const Eigen::Vector3d omega(1200.0, -35000.0, 250000.0);
  Bin bin;
  bin.omega_RA_deg_h = omega;
  bin.mean_output_deg_h = 249000.0;
  bin.temp_mean_C = 25.0 + 12.0;  // T_ref 25: dT = 12
  bin.temp_spread_C = 0.0;
  bin.dTdt_C_per_min = 0.7;
  std::unique_ptr<ceres::CostFunction> cost(
      WhitenedBinResidual::Create({{&bin, 1.0 / 0.5}}, 25.0, units::DegSToDegH(400)));
  const double* params[3] = {b.sf, b.bias, b.mis};
  double r = 0;
  double J_sf[kSfSize], J_bias[kBiasSize], J_mis[kMisSize];
  double* jac[3] = {J_sf, J_bias, J_mis};
  ASSERT_TRUE(cost->Evaluate(params, &r, jac));
  const int sizes[3] = {kSfSize, kBiasSize, kMisSize};
  for (int blk = 0; blk < 3; ++blk) {
    for (int i = 0; i < sizes[blk]; ++i) {
      ModelBlocks plus = b, minus = b;
      double* pp = blk == 0 ? plus.sf : blk == 1 ? plus.bias : plus.mis;
      double* pm = blk == 0 ? minus.sf : blk == 1 ? minus.bias : minus.mis;
      const double h = blk == 2 ? 1e-7 : 1e-4 * std::max(1.0, std::abs(pp[i]));
      pp[i] += h;
      pm[i] -= h;
      const double* p_plus[3] = {plus.sf, plus.bias, plus.mis};
      const double* p_minus[3] = {minus.sf, minus.bias, minus.mis};
      double r_plus, r_minus;
      cost->Evaluate(p_plus, &r_plus, nullptr);
      cost->Evaluate(p_minus, &r_minus, nullptr);
      const double numeric = (r_plus - r_minus) / (2 * h);
      const double analytic = jac[blk][i];
      EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "block " << blk << " index " << i;
    }
  }
  // A hand check of one entry: dr/d(bias) = -1 / ((1 + 1e-6 eps_K) sigma).
  EXPECT_NEAR(r, (249000.0 - Output_deg_h(b.sf, b.bias, b.mis, omega, c)) / 0.5, 1e-9);
  const double input = InertialInput_deg_h(InputAxis_RA(b.mis), omega);
  const double eps = ScaleFactorError_ppm(b.sf, input, c);
  EXPECT_NEAR(J_bias[kBias_deg_h], -1.0 / ((1 + 1e-6 * eps) * 0.5), 1e-12);
}

}  // namespace
}  // namespace gyrocal
