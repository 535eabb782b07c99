// model.h: THE forward model of gyrocal (DESIGN.md §1), and its inverse.
//
// There is one copy of the model. Simulation and compensation call these
// templates with T = double, every Ceres residual with T = ceres::Jet.
//
//   I      = a . omega_RA                                    (deg/h)
//   a      = [sin ty, -sin tx cos ty, cos tx cos ty]         (paper eq. 9)
//   E      = D_T1 dT + D_T2 dT^2 + D_Tdot dT/dt               (deg/h)
//            + sum_j g_j f_j + sum_{j<=k} gg_jk f_j f_k        (IEEE 1431)
//   eps_K  = eps_K0 + eps_K_T1 dT + 0.5 eps_K_asym sgn(I)
//            + eps_K_nl2 P2(I/I_fs) + eps_K_nl3 P3(I/I_fs)    (ppm)
//   w_out  = (I + E + D_F + D_R) / (1 + 1e-6 eps_K)           (IEEE 952 eq. 1)
//
// with dT = T - T_ref (degC), dT/dt in degC/min, f the specific force in
// case axes (g; +1 g along up at rest), D_R the random drift, and
// P2(x) = (3x^2 - 1)/2, P3(x) = (5x^3 - 3x)/2 the Legendre polynomials: they
// average to zero over rates spread evenly across +/- full scale, so eps_K0
// stays the mean scale-factor error. A positive eps_K makes the output
// smaller than the input.
//
// Parameter blocks (also the Ceres parameter blocks of the fit):
//   sf[kSfSize]     scale factor, ppm          (see SfIndex)
//   bias[kBiasSize] bias and environment, deg/h (see BiasIndex)
//   mis[kMisSize]   misalignment, rad          (see MisIndex)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "calib/units.h"

namespace gyrocal {

enum SfIndex { kEpsK0_ppm = 0, kEpsKAsym_ppm, kEpsKNl2_ppm, kEpsKNl3_ppm, kEpsKT1_ppm_per_C, kSfSize };
enum BiasIndex {
  kBias_deg_h = 0,
  kBiasT1_deg_h_per_C,
  kBiasT2_deg_h_per_C2,
  kBiasTdot_deg_h_per_C_min,
  // g-sensitivity (IEEE 1431): per g of specific force along IRX, IRY, IRA,
  // then per g^2 of the products XX, YY, AA, XY, XA, YA.
  kG_IRX_deg_h_per_g,
  kG_IRY_deg_h_per_g,
  kG_IRA_deg_h_per_g,
  kGG_XX_deg_h_per_g2,
  kGG_YY_deg_h_per_g2,
  kGG_AA_deg_h_per_g2,
  kGG_XY_deg_h_per_g2,
  kGG_XA_deg_h_per_g2,
  kGG_YA_deg_h_per_g2,
  kBiasSize
};
inline constexpr int kNumGTerms = 3, kNumGGTerms = 6;
enum MisIndex { kThetaX_rad = 0, kThetaY_rad, kMisSize };

// What the model needs besides the parameters and the rate.
struct ModelConditions {
  double dT_C = 0.0;              // T - T_ref
  double dTdt_C_per_min = 0.0;    // temperature rate
  double full_scale_deg_h = 1.0;  // I_fs of the nonlinearity polynomial (> 0)
  // Specific force in case axes (IRX, IRY, IRA), g, and the means of its
  // products XX, YY, AA, XY, XA, YA, g^2 (over a bin, the mean of the
  // product, not the product of the means).
  Eigen::Vector3d f_g = Eigen::Vector3d::Zero();
  std::array<double, 6> ff_g2{};
  void SetSpecificForce(const Eigen::Vector3d& f) {
    f_g = f;
    ff_g2 = {f(0) * f(0), f(1) * f(1), f(2) * f(2), f(0) * f(1), f(0) * f(2), f(1) * f(2)};
  }
};

namespace model_detail {
inline double ScalarPart(double x) { return x; }
template <typename Jet>
auto ScalarPart(const Jet& j) -> decltype(j.a) {
  return j.a;
}
}  // namespace model_detail

// Input axis IA in RA coordinates (exact, not small-angle).
template <typename T>
Eigen::Matrix<T, 3, 1> InputAxis_RA(const T* mis) {
  using std::cos;
  using std::sin;
  const T& tx = mis[kThetaX_rad];
  const T& ty = mis[kThetaY_rad];
  return Eigen::Matrix<T, 3, 1>(sin(ty), -sin(tx) * cos(ty), cos(tx) * cos(ty));
}

// Inertial input I = a . omega_RA, deg/h.
template <typename T>
T InertialInput_deg_h(const Eigen::Matrix<T, 3, 1>& a_RA, const Eigen::Vector3d& omega_RA_deg_h) {
  return a_RA(0) * omega_RA_deg_h(0) + a_RA(1) * omega_RA_deg_h(1) + a_RA(2) * omega_RA_deg_h(2);
}

// The scale-factor error's temperature curve, eps_K0 + eps_K_T1 dT (ppm):
// eps_K at dT = T - T_ref without the rate-dependent terms (asymmetry,
// nonlinearity). The curve the sheet draws and the thermal limits judge.
template <typename T>
T ThermalScaleFactorError_ppm(const T* sf, double dT_C) {
  return sf[kEpsK0_ppm] + sf[kEpsKT1_ppm_per_C] * dT_C;
}

// The bias's temperature curve, D_F + D_T1 dT + D_T2 dT^2 (deg/h): the
// drift at dT = T - T_ref of a gyro at rest at a steady temperature, without
// the g-terms. The curve the sheet draws and the thermal limits judge.
template <typename T>
T ThermalBias_deg_h(const T* bias, double dT_C) {
  return bias[kBias_deg_h] + bias[kBiasT1_deg_h_per_C] * dT_C + bias[kBiasT2_deg_h_per_C2] * (dT_C * dT_C);
}

// eps_K(T, I), ppm.
template <typename T>
T ScaleFactorError_ppm(const T* sf, const T& input_deg_h, const ModelConditions& c) {
  const double sign = model_detail::ScalarPart(input_deg_h) > 0.0   ? 1.0
                      : model_detail::ScalarPart(input_deg_h) < 0.0 ? -1.0
                                                                     : 0.0;
  const T x = input_deg_h / c.full_scale_deg_h;
  const T p2 = 0.5 * (3.0 * x * x - 1.0);
  const T p3 = 0.5 * (5.0 * x * x * x - 3.0 * x);
  return ThermalScaleFactorError_ppm(sf, c.dT_C) + 0.5 * sign * sf[kEpsKAsym_ppm] + sf[kEpsKNl2_ppm] * p2 +
         sf[kEpsKNl3_ppm] * p3;
}

// The g-sensitive part of the drift, deg/h.
template <typename T>
T GDrift_deg_h(const T* bias, const ModelConditions& c) {
  T d = bias[kG_IRX_deg_h_per_g] * c.f_g(0) + bias[kG_IRY_deg_h_per_g] * c.f_g(1) +
        bias[kG_IRA_deg_h_per_g] * c.f_g(2);
  for (int j = 0; j < kNumGGTerms; ++j) d += bias[kGG_XX_deg_h_per_g2 + j] * c.ff_g2[j];
  return d;
}

// E + D_F: environmental drift plus bias, deg/h.
template <typename T>
T Drift_deg_h(const T* bias, const ModelConditions& c) {
  return ThermalBias_deg_h(bias, c.dT_C) + bias[kBiasTdot_deg_h_per_C_min] * c.dTdt_C_per_min +
         GDrift_deg_h(bias, c);
}

// w_out from the inertial input I (deg/h). random_drift_deg_h is D_R.
template <typename T>
T OutputFromInput_deg_h(const T* sf, const T* bias, const T& input_deg_h, const ModelConditions& c,
                        double random_drift_deg_h = 0.0) {
  const T eps_K_ppm = ScaleFactorError_ppm(sf, input_deg_h, c);
  return (input_deg_h + Drift_deg_h(bias, c) + random_drift_deg_h) / units::OnePlusPpm(eps_K_ppm);
}

// The whole forward model: w_out for the case rate omega_RA (deg/h).
template <typename T>
T Output_deg_h(const T* sf, const T* bias, const T* mis, const Eigen::Vector3d& omega_RA_deg_h,
               const ModelConditions& c) {
  const T input_deg_h = InertialInput_deg_h(InputAxis_RA(mis), omega_RA_deg_h);
  return OutputFromInput_deg_h(sf, bias, input_deg_h, c);
}

// The inverse (compensation, paper eq. 21/27):
//   I_hat = (1 + 1e-6 eps_K(T, I_hat)) w_out - E - D_F,
// solved by fixed-point iteration from I_hat = w_out. The contraction factor
// is 1e-6 w_out d(eps_K)/dI, tiny for any real gyro, so a few iterations reach
// rounding. With an asymmetry term the forward model jumps at I = 0 by
// (E + D_F) * 1e-6 * eps_K_asym; an output inside that gap has no exact
// inverse and maps to I_hat = 0.
inline double CompensateRate_deg_h(const double* sf, const double* bias, double w_out_deg_h,
                                   const ModelConditions& c) {
  const double drift_deg_h = Drift_deg_h(bias, c);
  double input_deg_h = w_out_deg_h;
  int sign_flips = 0;
  for (int iter = 0; iter < 60; ++iter) {
    const double next =
        units::OnePlusPpm(ScaleFactorError_ppm(sf, input_deg_h, c)) * w_out_deg_h - drift_deg_h;
    if ((next > 0.0) != (input_deg_h > 0.0) && iter > 0 && ++sign_flips > 2) return 0.0;
    if (std::abs(next - input_deg_h) <= 1e-15 * std::abs(next) || next == input_deg_h) return next;
    input_deg_h = next;
  }
  return input_deg_h;
}

}  // namespace gyrocal
