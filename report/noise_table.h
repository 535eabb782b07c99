// noise_table.h: the identified noise terms as the console table, with the
// Annex C slope-line read-outs.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "estimators/noise_fit.h"

namespace gyrocal {

std::string NoiseTermTable(const NoiseFitResult& fit);

// The terms the data do not show, each with its bound where the curve gives
// one: "B_deg_h < 14 deg/h (k = 2)" (upper_bound_k2, else upper_bound at
// k = 1), the others by name; empty when every term is determined.
std::string NoiseBoundsText(const std::array<Estimate, kNoiseSize>& terms);

// The fit against the data: chi2/dof, then per tau the data's and the
// model's deviation, their ratio, and whether the model is inside the 68%
// bounds ("missed": beyond twice their width).
std::string NoiseModelCheckTable(const NoiseModelCheck& check);

// The Allan deviation table (io/allan_table.h) of the points, in `unit`.
std::string AllanTableText(const std::vector<AdevPoint>& adev, const std::string& unit);

}  // namespace gyrocal
