// svg_plot.h: small self-contained SVG charts for the spec sheet (no
// external program, so the HTML page carries its plots inline).
#pragma once

#include <string>
#include <vector>

#include "report/escape.h"  // XmlEscape, for the charts' text and the sheet

namespace gyrocal {

struct SvgSeries {
  std::string label;
  std::string color = "#1f3a93";
  bool points = true;                 // markers; false: a line
  bool dashed = false;
  std::vector<double> x, y;
  std::vector<double> y_lo, y_hi;     // error bars (optional, same length)
  // A band: the area between y_lo and y_hi over x (a confidence band),
  // drawn as one shaded polygon of class "sigma-band" behind the lines.
  bool area = false;
};

// A shaded stretch of x (a station's span), labelled at its top.
struct SvgBand {
  double x0 = 0, x1 = 0;
  std::string label;
};

struct SvgChart {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<SvgSeries> series;
  std::vector<SvgBand> bands;  // drawn behind the series
  // Renders at width x height; an empty chart says so.
  std::string Render(int width = 720, int height = 420) const;
};

}  // namespace gyrocal
