#include "report/import_plot.h"

#include <algorithm>

#include "calib/units.h"
#include "report/svg_plot.h"

namespace gyrocal {

namespace {

struct Curves {
  SvgSeries table, gyro;
};

// Means over groups of `step` blocks of each log, on the canonical time axis.
Curves CurvesOf(const Plan& plan, const ImportResult& r) {
  Curves c;
  c.table.label = "measured table rate";
  c.gyro.label = "gyro output";
  c.table.points = c.gyro.points = false;
  c.gyro.color = "#b03a2e";
  size_t blocks = 0;
  for (const RawLog& log : r.logs) blocks += log.blocks.size();
  const size_t step = std::max<size_t>(1, (blocks + 1999) / 2000);
  const double S0 = plan.S0_arcsec_per_pulse.value_or(1.0);
  for (size_t k = 0; k < r.logs.size(); ++k) {
    const RawLog& log = r.logs[k];
    for (size_t i = 0; i < log.blocks.size(); i += step) {
      double t = 0, n = 0, table = 0, output = 0;
      for (size_t j = i; j < std::min(log.blocks.size(), i + step); ++j) {
        const LogBlock& b = log.blocks[j];
        t += 0.5 * (b.t_first_s + b.t_last_s) * static_cast<double>(b.samples);
        n += static_cast<double>(b.samples);
        table += b.sum_table_rate_deg_s;
        output += b.sum_output;
      }
      const double time_s = t / n + r.time_offset_s[k];
      const double gyro_deg_s =
          units::DegHToDegS(OutputToRate_deg_h(log.output_kind, output / n, log.sample_interval_s, S0));
      if (log.has_table_rate) {
        c.table.x.push_back(time_s);
        c.table.y.push_back(table / n);
      }
      c.gyro.x.push_back(time_s);
      c.gyro.y.push_back(gyro_deg_s);
    }
  }
  return c;
}

std::vector<SvgBand> Sorted(std::vector<SvgBand> bands) {
  std::sort(bands.begin(), bands.end(), [](const SvgBand& a, const SvgBand& b) { return a.x0 < b.x0; });
  return bands;
}

std::vector<SvgBand> StationBands(const Plan& plan, const ImportResult& r) {
  std::vector<SvgBand> bands;
  for (const ImportedStation& s : r.stations)
    bands.push_back({s.t_start_s + r.time_offset_s[s.log], s.t_end_s + r.time_offset_s[s.log],
                     plan.stations[s.station].id});
  return Sorted(std::move(bands));
}

// A chart's SVG placed `y` pixels down in the page.
std::string Placed(const std::string& svg, int y) { return "<svg y=\"" + std::to_string(y) + "\"" + svg.substr(4); }

constexpr int kWidth = 960, kHeight = 380;

// The charts one above the other in one SVG page.
std::string Page(const std::vector<SvgChart>& charts) {
  const int height = kHeight * static_cast<int>(charts.size());
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(kWidth) + "\" height=\"" +
                    std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(kWidth) + " " +
                    std::to_string(height) + "\">\n";
  for (size_t i = 0; i < charts.size(); ++i)
    svg += Placed(charts[i].Render(kWidth, kHeight), kHeight * static_cast<int>(i));
  return svg + "</svg>\n";
}

// Means of `values` over groups of consecutive rows, at most about 2000.
SvgSeries RowMeans(const std::vector<double>& t_s, const std::vector<double>& values, std::string label,
                   std::string color) {
  SvgSeries s;
  s.label = std::move(label);
  s.color = std::move(color);
  s.points = false;
  const size_t n = std::min(t_s.size(), values.size()), step = std::max<size_t>(1, (n + 1999) / 2000);
  for (size_t i = 0; i < n; i += step) {
    const size_t end = std::min(n, i + step);
    double t = 0, v = 0;
    for (size_t j = i; j < end; ++j) {
      t += t_s[j];
      v += values[j];
    }
    s.x.push_back(t / static_cast<double>(end - i));
    s.y.push_back(v / static_cast<double>(end - i));
  }
  return s;
}

}  // namespace

std::string ImportPlotSvg(const Plan& plan, const ImportResult& r) {
  const Curves c = CurvesOf(plan, r);
  const std::vector<SvgBand> bands = StationBands(plan, r);
  std::vector<SvgChart> charts;
  if (!c.table.x.empty()) {
    SvgChart table;
    table.title = "Import into " + plan.name + ": measured table rate, stations shaded";
    table.x_label = "time [s]";
    table.y_label = "table rate [deg/s]";
    table.series = {c.table};
    table.bands = bands;
    charts.push_back(table);
  }
  SvgChart gyro;
  gyro.title = charts.empty() ? "Import into " + plan.name + ": gyro output, stations shaded" : "gyro output";
  gyro.x_label = "time [s]";
  gyro.y_label = "gyro output [deg/s]";
  gyro.series = {c.gyro};
  gyro.bands = bands;
  charts.push_back(gyro);
  return Page(charts);
}

std::string TriadImportPlotSvg(const Plan& plan, const TriadImportResult& r) {
  std::vector<SvgBand> bands;
  for (const TriadImportedStation& s : r.stations) bands.push_back({s.t_start_s, s.t_end_s, plan.stations[s.station].id});
  bands = Sorted(std::move(bands));
  SvgChart rates;
  rates.title = "Import into " + plan.name + ": the three gyros' rates, stations shaded";
  rates.x_label = "time [s]";
  rates.y_label = "gyro rate [deg/s]";
  static const char* const kColors[] = {"#1f3a93", "#b03a2e", "#1e8449"};
  static const char* const kNames[] = {"gyro x", "gyro y", "gyro z"};
  for (int i = 0; i < 3; ++i) rates.series.push_back(RowMeans(r.rows_t_s, r.rows_rate_deg_s[i], kNames[i], kColors[i]));
  rates.bands = bands;
  std::vector<SvgChart> charts = {rates};
  if (!r.rows_temp_C.empty()) {
    SvgChart temp;
    temp.title = "temperature";
    temp.x_label = "time [s]";
    temp.y_label = "temp [degC]";
    temp.series = {RowMeans(r.rows_t_s, r.rows_temp_C, "temp_C", "#7d3c98")};
    temp.bands = bands;
    charts.push_back(temp);
  }
  return Page(charts);
}

}  // namespace gyrocal
