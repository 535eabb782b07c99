// noise_table.h: the identified noise terms as the console table, with the
// Annex C slope-line read-outs.
#pragma once

#include <string>

#include "estimators/noise_fit.h"

namespace gyrocal {

std::string NoiseTermTable(const NoiseFitResult& fit);

}  // namespace gyrocal
