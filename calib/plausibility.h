// plausibility.h: the wrong answers that still fit. Data in the wrong unit,
// or from a gyro or table counting the other way, give a model that fits and
// numbers that look like a gyro's; these checks find them before and after
// the fit.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/params.h"
#include "calib/plan.h"
#include "calib/spec.h"

namespace gyrocal {

// Each station whose reference rate about the nominal input axis (IRA) is at
// least 1 deg/s: its mean output over that rate. Near 1 for a sound gyro
// (within eps_K and bias over rate).
struct StationRatio {
  int station = 0;
  double reference_deg_h = 0, output_deg_h = 0;
  double ratio = 0;
};
std::vector<StationRatio> OutputToReferenceRatios(const std::vector<Bin>& bins);

// "gyro y: " for one gyro of a triad's plan (its column is the one to look
// at), "" for a single gyro's: the lead of every message about one gyro.
std::string GyroOf(const Plan& plan);

// Throws Error naming data_path and the station when a ratio lies within 5%
// of a unit factor (3600, 60, 180/pi, 180/pi * 3600, or their inverses) or
// of -1, with a hint that names the likely mistake (of the nearest factor)
// and the word "unit" or "sign".
void CheckOutputScale(const Plan& plan, const std::vector<Bin>& bins, const std::string& data_path);

// The likely unit slip when most of a log's plateaus (`observed_deg_s`,
// those not still) are one suspect factor (3600, 180/pi, 60, their products
// and inverses; within 5%) times one of the plan's rates (`planned_deg_s`):
// a clause for the message that found no match ("; 6 of the 8 moving
// plateaus are 0.0175 times a plan's rate: HINT (unit)"), or "".
std::string UnitSlipClause(const std::vector<double>& observed_deg_s, const std::vector<double>& planned_deg_s);

// A determined parameter outside its plausible range for the grade
// (PlausibleAbs) by more than kImplausibleSigmas of its sigmas (a value the
// noise alone can carry past the edge is no evidence of a mistake; a unit
// or sign slip lands far beyond it): its index, or nullopt. values,
// determined and sigmas (none: 0) are indexed like kParams.
inline constexpr double kImplausibleSigmas = 3.0;
std::optional<int> ImplausibleParameter(const std::array<double, kParams.size()>& values,
                                        const std::array<bool, kParams.size()>& determined,
                                        Grade grade = Grade::kTactical,
                                        const std::array<double, kParams.size()>* sigmas = nullptr);

// The first determined parameter of a fitted spec (one with a sigma) that
// lies outside its plausible range for the grade by more than
// kImplausibleSigmas of its sigma; none when all are plausible.
std::optional<int> ImplausibleSpecParameter(const Spec& spec, Grade grade);

// Throws Error naming data_path when a determined parameter of a fitted spec
// (one with a sigma) lies outside its plausible range for the grade: the
// parameter, its value, the range and a unit or sign hint (for eps_K the
// output-to-input ratio it stands for); `who` ("gyro x: ") leads the text.
// For gyro triad_axis (0..2) of a triad or IMU the parameter is named as
// the triad's spec names it (z.g_Z_deg_h_per_g, not g_IRA_deg_h_per_g).
// The one post-fit check of every path (single gyro, triad, IMU).
void RefuseImplausibleSpec(const Spec& spec, Grade grade, const std::string& data_path, const std::string& who = "",
                           int triad_axis = -1);

}  // namespace gyrocal
