// allan_plot.h: the log-log Allan deviation plot, drawn by gnuplot to SVG.
#pragma once

#include <string>
#include <vector>

#include "estimators/allan.h"
#include "estimators/noise_fit.h"

namespace gyrocal {

// Draws the Allan deviation with its 68% bounds, the fitted total and each
// detected term's line (deg/h). Returns false with *why when gnuplot is
// missing or fails; the SVG is written atomically.
bool PlotAllan(const std::vector<AdevPoint>& adev, double to_deg_h, const NoiseFitResult& fit,
               const std::string& title, const std::string& svg_path, std::string* why);

}  // namespace gyrocal
