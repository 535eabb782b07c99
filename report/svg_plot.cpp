#include "report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gyrocal {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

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

}  // namespace

std::string SvgChart::Render(int width, int height) const {
  const double left = 80, right = 170, top = 36, bottom = 52;
  const double pw = width - left - right, ph = height - top - bottom;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double lo = s.y_lo.empty() ? s.y[i] : s.y_lo[i], hi = s.y_hi.empty() ? s.y[i] : s.y_hi[i];
      if ((log_x && !(s.x[i] > 0)) || (log_y && !(lo > 0)) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, lo);
      y1 = std::max(y1, hi);
    }
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
                    std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " +
                    std::to_string(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Num(left) + "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">" + XmlEscape(title) + "</text>\n";
  if (!(x1 >= x0) || !(y1 >= y0)) {
    svg += "<text x=\"" + Num(left) + "\" y=\"" + Num(top + ph / 2) + "\">no data for this plot</text>\n</svg>\n";
    return svg;
  }
  auto tx = [&](double v) { return log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return log_y ? std::log10(v) : v; };
  double ax0 = tx(x0), ax1 = tx(x1), ay0 = ty(y0), ay1 = ty(y1);
  if (log_x) { ax0 = std::floor(ax0); ax1 = std::ceil(ax1); }
  if (log_y) { ay0 = std::floor(ay0); ay1 = std::ceil(ay1); }
  if (ax1 - ax0 < 1e-12) { ax0 -= 1; ax1 += 1; }
  if (ay1 - ay0 < 1e-12 * std::max(1.0, std::abs(ay0))) { const double d = std::max(1.0, std::abs(ay0)) * 0.1; ay0 -= d; ay1 += d; }
  if (!log_y) { const double pad = 0.08 * (ay1 - ay0); ay0 -= pad; ay1 += pad; }
  if (!log_x) { const double pad = 0.05 * (ax1 - ax0); ax0 -= pad; ax1 += pad; }
  auto px = [&](double v) { return left + (tx(v) - ax0) / (ax1 - ax0) * pw; };
  auto py = [&](double v) { return top + ph - (ty(v) - ay0) / (ay1 - ay0) * ph; };
  // Frame, grid and ticks.
  svg += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(pw) + "\" height=\"" + Num(ph) +
         "\" fill=\"none\" stroke=\"#333\"/>\n";
  auto grid = [&](bool is_x, double a0, double a1, bool log) {
    std::vector<double> ticks;
    if (log)
      for (double e = a0; e <= a1 + 1e-9; e += 1) ticks.push_back(std::pow(10.0, e));
    else
      ticks = LinearTicks(a0, a1);
    for (double t : ticks) {
      if (is_x) {
        const double x = px(t);
        svg += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(top) + "\" x2=\"" + Num(x) + "\" y2=\"" + Num(top + ph) +
               "\" stroke=\"#ddd\"/>\n<text x=\"" + Num(x) + "\" y=\"" + Num(top + ph + 16) +
               "\" text-anchor=\"middle\">" + Tick(t) + "</text>\n";
      } else {
        const double y = py(t);
        svg += "<line x1=\"" + Num(left) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(left + pw) + "\" y2=\"" + Num(y) +
               "\" stroke=\"#ddd\"/>\n<text x=\"" + Num(left - 6) + "\" y=\"" + Num(y + 4) +
               "\" text-anchor=\"end\">" + Tick(t) + "</text>\n";
      }
    }
  };
  grid(true, ax0, ax1, log_x);
  grid(false, ay0, ay1, log_y);
  svg += "<text x=\"" + Num(left + pw / 2) + "\" y=\"" + Num(height - 12) + "\" text-anchor=\"middle\">" +
         XmlEscape(x_label) + "</text>\n";
  svg += "<text transform=\"translate(18," + Num(top + ph / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         XmlEscape(y_label) + "</text>\n";
  // Series and legend.
  double legend_y = top + 10;
  for (const auto& s : series) {
    std::string path;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if ((log_x && !(s.x[i] > 0)) || (log_y && !(s.y[i] > 0)) || !std::isfinite(s.y[i])) continue;
      const double x = px(s.x[i]), y = py(s.y[i]);
      if (s.points) {
        if (!s.y_lo.empty())
          svg += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(py(s.y_lo[i])) + "\" x2=\"" + Num(x) + "\" y2=\"" +
                 Num(py(s.y_hi[i])) + "\" stroke=\"" + s.color + "\"/>\n";
        svg += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) + "\" r=\"3\" fill=\"" + s.color + "\"/>\n";
      } else {
        path += (path.empty() ? "M" : " L") + Num(x) + " " + Num(y);
      }
    }
    if (!path.empty())
      svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"2\"" +
             (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    const double lx = left + pw + 12;
    if (s.points)
      svg += "<circle cx=\"" + Num(lx + 8) + "\" cy=\"" + Num(legend_y - 4) + "\" r=\"3\" fill=\"" + s.color + "\"/>\n";
    else
      svg += "<line x1=\"" + Num(lx) + "\" y1=\"" + Num(legend_y - 4) + "\" x2=\"" + Num(lx + 16) + "\" y2=\"" +
             Num(legend_y - 4) + "\" stroke=\"" + s.color + "\" stroke-width=\"2\"" +
             (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
    svg += "<text x=\"" + Num(lx + 22) + "\" y=\"" + Num(legend_y) + "\">" + XmlEscape(s.label) + "</text>\n";
    legend_y += 18;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace gyrocal
