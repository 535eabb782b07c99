#include "report/import_summary.h"

#include <cmath>
#include <cstdio>

namespace gyrocal {

namespace {

std::string Cell(double x, const char* format) {
  if (std::isnan(x)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

// One station's cells: id, start, end, samples, missing, measured and
// commanded table rate, temperature.
std::vector<std::string> Row(const Plan& plan, const ImportedStation& s) {
  const Station& st = plan.stations[s.station];
  return {st.id,
          Cell(s.t_start_s, "%.3f"),
          Cell(s.t_end_s, "%.3f"),
          std::to_string(s.samples),
          std::to_string(s.missing),
          Cell(s.table_rate_deg_s, "%.6g"),
          Cell(st.table_rate_deg_s, "%.6g"),
          Cell(s.temp_C, "%.2f")};
}

const char* kHeads[] = {"station", "start [s]", "end [s]", "samples", "missing", "table [deg/s]", "commanded [deg/s]",
                        "temp [degC]"};

}  // namespace

std::string ImportSummaryText(const Plan& plan, const ImportResult& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %12s %12s %9s %8s %14s %18s %11s\n", kHeads[0], kHeads[1], kHeads[2],
                kHeads[3], kHeads[4], kHeads[5], kHeads[6], kHeads[7]);
  out += line;
  for (const ImportedStation& s : r.stations) {
    const auto c = Row(plan, s);
    std::snprintf(line, sizeof line, "%-14s %12s %12s %9s %8s %14s %18s %11s\n", c[0].c_str(), c[1].c_str(),
                  c[2].c_str(), c[3].c_str(), c[4].c_str(), c[5].c_str(), c[6].c_str(), c[7].c_str());
    out += line;
  }
  for (const auto& u : r.unmatched) {
    std::snprintf(line, sizeof line, "left out (matches no station): %s %.3f .. %.3f s, mean %.6g deg/s\n",
                  r.logs[u.log].path.c_str(), u.plateau.t_begin_s, u.plateau.t_end_s, u.plateau.mean);
    out += line;
  }
  return out;
}

std::string ImportSummaryMarkdown(const Plan& plan, const ImportResult& r) {
  std::string md = "# Import into plan " + plan.path + "\n\n|";
  for (const char* h : kHeads) md += std::string(" ") + h + " |";
  md += "\n|";
  for (size_t i = 0; i < sizeof kHeads / sizeof kHeads[0]; ++i) md += " --- |";
  md += "\n";
  for (const ImportedStation& s : r.stations) {
    md += "|";
    for (const auto& c : Row(plan, s)) md += " " + c + " |";
    md += "\n";
  }
  if (!r.unmatched.empty()) {
    md += "\nPlateaus that match no station, left out:\n\n";
    for (const auto& u : r.unmatched)
      md += "- `" + r.logs[u.log].path + "` " + Cell(u.plateau.t_begin_s, "%.3f") + " .. " +
            Cell(u.plateau.t_end_s, "%.3f") + " s, mean " + Cell(u.plateau.mean, "%.6g") + " deg/s\n";
  }
  md += "\nLogs:\n\n";
  for (size_t k = 0; k < r.logs.size(); ++k)
    md += "- `" + r.logs[k].path + "`" +
          (r.time_offset_s[k] != 0 ? " (times moved on by " + Cell(r.time_offset_s[k], "%.6g") + " s)" : "") + "\n";
  return md;
}

}  // namespace gyrocal
