#include "report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gyrocal {

namespace {

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string Tick(double v) {
  char b[32];
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3))
    std::snprintf(b, sizeof b, "%.0e", v);
  else
    std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// "Nice" linear ticks over [lo, hi].
std::vector<double> LinearTicks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) {
      step = f * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0 : v);
  return t;
}

// The plotting area and the maps from data to pixels.
struct Axes {
  double left = 80, right = 170, top = 36, bottom = 52;
  double pw = 0, ph = 0;
  bool log_x = false, log_y = false;
  double ax0 = 0, ax1 = 0, ay0 = 0, ay1 = 0;  // axis range, log10 on a log axis
  double tx(double v) const { return log_x ? std::log10(v) : v; }
  double ty(double v) const { return log_y ? std::log10(v) : v; }
  double px(double v) const { return left + (tx(v) - ax0) / (ax1 - ax0) * pw; }
  double py(double v) const { return top + ph - (ty(v) - ay0) / (ay1 - ay0) * ph; }
};

// The data's extent over every series (bounds included), leaving out what a
// log axis cannot show; empty (x1 < x0) without data.
void DataExtent(const std::vector<SvgSeries>& series, bool log_x, bool log_y, double* x0, double* x1, double* y0,
                double* y1) {
  *x0 = *y0 = INFINITY;
  *x1 = *y1 = -INFINITY;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double lo = s.y_lo.empty() ? s.y[i] : s.y_lo[i], hi = s.y_hi.empty() ? s.y[i] : s.y_hi[i];
      if ((log_x && !(s.x[i] > 0)) || (log_y && !(lo > 0)) || !std::isfinite(s.y[i])) continue;
      *x0 = std::min(*x0, s.x[i]);
      *x1 = std::max(*x1, s.x[i]);
      *y0 = std::min(*y0, lo);
      *y1 = std::max(*y1, hi);
    }
}

// Log axes span whole decades; linear ones get a margin; a flat range is
// opened up.
void SetRange(double x0, double x1, double y0, double y1, Axes* a) {
  a->ax0 = a->tx(x0);
  a->ax1 = a->tx(x1);
  a->ay0 = a->ty(y0);
  a->ay1 = a->ty(y1);
  if (a->log_x) { a->ax0 = std::floor(a->ax0); a->ax1 = std::ceil(a->ax1); }
  if (a->log_y) { a->ay0 = std::floor(a->ay0); a->ay1 = std::ceil(a->ay1); }
  if (a->ax1 - a->ax0 < 1e-12) { a->ax0 -= 1; a->ax1 += 1; }
  if (a->ay1 - a->ay0 < 1e-12 * std::max(1.0, std::abs(a->ay0))) {
    const double d = std::max(1.0, std::abs(a->ay0)) * 0.1;
    a->ay0 -= d;
    a->ay1 += d;
  }
  if (!a->log_y) { const double pad = 0.08 * (a->ay1 - a->ay0); a->ay0 -= pad; a->ay1 += pad; }
  if (!a->log_x) { const double pad = 0.05 * (a->ax1 - a->ax0); a->ax0 -= pad; a->ax1 += pad; }
}

// Grid lines and tick labels of one axis.
std::string Grid(const Axes& a, bool is_x) {
  const double a0 = is_x ? a.ax0 : a.ay0, a1 = is_x ? a.ax1 : a.ay1;
  std::vector<double> ticks;
  if (is_x ? a.log_x : a.log_y)
    for (double e = a0; e <= a1 + 1e-9; e += 1) ticks.push_back(std::pow(10.0, e));
  else
    ticks = LinearTicks(a0, a1);
  std::string svg;
  for (double t : ticks) {
    if (is_x) {
      const double x = a.px(t);
      svg += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(a.top) + "\" x2=\"" + Num(x) + "\" y2=\"" + Num(a.top + a.ph) +
             "\" stroke=\"#ddd\"/>\n<text x=\"" + Num(x) + "\" y=\"" + Num(a.top + a.ph + 16) +
             "\" text-anchor=\"middle\">" + Tick(t) + "</text>\n";
    } else {
      const double y = a.py(t);
      svg += "<line x1=\"" + Num(a.left) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(a.left + a.pw) + "\" y2=\"" +
             Num(y) + "\" stroke=\"#ddd\"/>\n<text x=\"" + Num(a.left - 6) + "\" y=\"" + Num(y + 4) +
             "\" text-anchor=\"end\">" + Tick(t) + "</text>\n";
    }
  }
  return svg;
}

// An area series: the polygon along y_hi and back along y_lo, and its
// legend swatch.
std::string Area(const Axes& a, const SvgSeries& s, double legend_y) {
  std::string upper, lower;
  for (size_t i = 0; i < s.x.size() && i < s.y_lo.size() && i < s.y_hi.size(); ++i) {
    if (!std::isfinite(s.y_lo[i]) || !std::isfinite(s.y_hi[i])) continue;
    upper += Num(a.px(s.x[i])) + "," + Num(a.py(s.y_hi[i])) + " ";
    lower = Num(a.px(s.x[i])) + "," + Num(a.py(s.y_lo[i])) + " " + lower;
  }
  std::string svg;
  if (!upper.empty())
    svg += "<polygon class=\"sigma-band\" points=\"" + upper + lower.substr(0, lower.size() - 1) + "\" fill=\"" +
           s.color + "\" fill-opacity=\"0.2\" stroke=\"none\"/>\n";
  const double lx = a.left + a.pw + 12;
  svg += "<rect x=\"" + Num(lx) + "\" y=\"" + Num(legend_y - 9) + "\" width=\"16\" height=\"10\" fill=\"" + s.color +
         "\" fill-opacity=\"0.2\"/>\n";
  svg += "<text x=\"" + Num(lx + 22) + "\" y=\"" + Num(legend_y) + "\">" + XmlEscape(s.label) + "</text>\n";
  return svg;
}

// One series (points with their bounds, or a line) and its legend entry.
std::string Series(const Axes& a, const SvgSeries& s, double legend_y) {
  if (s.area) return Area(a, s, legend_y);
  std::string svg, path;
  for (size_t i = 0; i < s.x.size(); ++i) {
    if ((a.log_x && !(s.x[i] > 0)) || (a.log_y && !(s.y[i] > 0)) || !std::isfinite(s.y[i])) continue;
    const double x = a.px(s.x[i]), y = a.py(s.y[i]);
    if (s.points) {
      if (!s.y_lo.empty())
        svg += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(a.py(s.y_lo[i])) + "\" x2=\"" + Num(x) + "\" y2=\"" +
               Num(a.py(s.y_hi[i])) + "\" stroke=\"" + s.color + "\"/>\n";
      svg += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) + "\" r=\"3\" fill=\"" + s.color + "\"/>\n";
    } else {
      path += (path.empty() ? "M" : " L") + Num(x) + " " + Num(y);
    }
  }
  const std::string dash = s.dashed ? " stroke-dasharray=\"6 4\"" : "";
  if (!path.empty())
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"2\"" + dash + "/>\n";
  const double lx = a.left + a.pw + 12;
  if (s.points)
    svg += "<circle cx=\"" + Num(lx + 8) + "\" cy=\"" + Num(legend_y - 4) + "\" r=\"3\" fill=\"" + s.color + "\"/>\n";
  else
    svg += "<line x1=\"" + Num(lx) + "\" y1=\"" + Num(legend_y - 4) + "\" x2=\"" + Num(lx + 16) + "\" y2=\"" +
           Num(legend_y - 4) + "\" stroke=\"" + s.color + "\" stroke-width=\"2\"" + dash + "/>\n";
  svg += "<text x=\"" + Num(lx + 22) + "\" y=\"" + Num(legend_y) + "\">" + XmlEscape(s.label) + "</text>\n";
  return svg;
}

// The bands, alternately shaded so that neighbours stay apart, each label
// turned upright along its band's left edge when the band is narrow.
std::string Bands(const Axes& a, const std::vector<SvgBand>& bands) {
  std::string svg;
  for (size_t i = 0; i < bands.size(); ++i) {
    const double x0 = std::max(a.left, a.px(bands[i].x0)), x1 = std::min(a.left + a.pw, a.px(bands[i].x1));
    if (!(x1 > x0)) continue;
    svg += "<rect class=\"band\" x=\"" + Num(x0) + "\" y=\"" + Num(a.top) + "\" width=\"" + Num(x1 - x0) +
           "\" height=\"" + Num(a.ph) + "\" fill=\"" + (i % 2 ? "#d6e4f0" : "#e8f0d8") + "\"/>\n";
    if (bands[i].label.empty()) continue;
    const bool upright = x1 - x0 < 7.0 * static_cast<double>(bands[i].label.size());
    svg += upright ? "<text font-size=\"10\" transform=\"translate(" + Num(x0 + 10) + "," + Num(a.top + 4) +
                         ") rotate(90)\">" + XmlEscape(bands[i].label) + "</text>\n"
                   : "<text font-size=\"10\" x=\"" + Num(x0 + 3) + "\" y=\"" + Num(a.top + 12) + "\">" +
                         XmlEscape(bands[i].label) + "</text>\n";
  }
  return svg;
}

}  // namespace

std::string SvgChart::Render(int width, int height) const {
  Axes a;
  a.pw = width - a.left - a.right;
  a.ph = height - a.top - a.bottom;
  a.log_x = log_x;
  a.log_y = log_y;
  double x0, x1, y0, y1;
  DataExtent(series, log_x, log_y, &x0, &x1, &y0, &y1);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
                    std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " +
                    std::to_string(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Num(a.left) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" + XmlEscape(title) + "</text>\n";
  if (!(x1 >= x0) || !(y1 >= y0)) {
    svg += "<text x=\"" + Num(a.left) + "\" y=\"" + Num(a.top + a.ph / 2) + "\">no data for this plot</text>\n</svg>\n";
    return svg;
  }
  SetRange(x0, x1, y0, y1, &a);
  svg += Bands(a, bands);
  svg += "<rect x=\"" + Num(a.left) + "\" y=\"" + Num(a.top) + "\" width=\"" + Num(a.pw) + "\" height=\"" + Num(a.ph) +
         "\" fill=\"none\" stroke=\"#333\"/>\n";
  svg += Grid(a, true) + Grid(a, false);
  svg += "<text x=\"" + Num(a.left + a.pw / 2) + "\" y=\"" + Num(height - 12) + "\" text-anchor=\"middle\">" +
         XmlEscape(x_label) + "</text>\n";
  svg += "<text transform=\"translate(18," + Num(a.top + a.ph / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         XmlEscape(y_label) + "</text>\n";
  // Bands first, so that lines and points stay visible on them; legend
  // entries keep the series' order.
  std::string areas, rest;
  double legend_y = a.top + 10;
  for (const auto& s : series) {
    (s.area ? areas : rest) += Series(a, s, legend_y);
    legend_y += 18;
  }
  svg += areas + rest;
  svg += "</svg>\n";
  return svg;
}

}  // namespace gyrocal
