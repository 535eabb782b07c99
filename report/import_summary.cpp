#include "report/import_summary.h"

#include <cmath>
#include <cstdio>
#include <iterator>

#include "calib/saturation.h"
#include "report/escape.h"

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

// One line of the console table: each cell padded to its column (a longer
// one is not cut, so the line keeps its end), the station id made one line.
std::string TextLine(std::vector<std::string> cells) {
  static constexpr size_t kWidths[] = {14, 12, 12, 9, 8, 14, 18, 11};
  cells[0] = PlainText(cells[0]);
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string pad(cells[i].size() < kWidths[i] ? kWidths[i] - cells[i].size() : 0, ' ');
    line += (i ? " " : "") + (i == 0 ? cells[i] + pad : pad + cells[i]);
  }
  return line + "\n";
}

}  // namespace

std::string ImportSummaryText(const Plan& plan, const ImportResult& r) {
  std::string out = TextLine(std::vector<std::string>(std::begin(kHeads), std::end(kHeads)));
  for (const ImportedStation& s : r.stations) out += TextLine(Row(plan, s));
  for (const auto& u : r.unmatched)
    out += "left out (matches no station): " + PlainText(r.logs[u.log].path) + " " + Cell(u.plateau.t_begin_s, "%.3f") +
           " .. " + Cell(u.plateau.t_end_s, "%.3f") + " s, mean " + Cell(u.plateau.mean, "%.6g") + " deg/s\n";
  return out;
}

std::string ImportSummaryMarkdown(const Plan& plan, const ImportResult& r) {
  std::string md = "# Import into plan " + MarkdownCode(plan.path) + "\n\n|";
  for (const char* h : kHeads) md += std::string(" ") + h + " |";
  md += "\n|";
  for (size_t i = 0; i < std::size(kHeads); ++i) md += " --- |";
  md += "\n";
  for (const ImportedStation& s : r.stations) {
    md += "|";
    for (const auto& c : Row(plan, s)) md += " " + MarkdownText(c) + " |";
    md += "\n";
  }
  if (!r.unmatched.empty()) {
    md += "\nPlateaus that match no station, left out:\n\n";
    for (const auto& u : r.unmatched)
      md += "- " + MarkdownCode(r.logs[u.log].path) + " " + Cell(u.plateau.t_begin_s, "%.3f") + " .. " +
            Cell(u.plateau.t_end_s, "%.3f") + " s, mean " + Cell(u.plateau.mean, "%.6g") + " deg/s\n";
  }
  md += "\nLogs:\n\n";
  for (size_t k = 0; k < r.logs.size(); ++k)
    md += "- " + MarkdownCode(r.logs[k].path) +
          (r.time_offset_s[k] != 0 ? " (times moved on by " + Cell(r.time_offset_s[k], "%.6g") + " s)" : "") + "\n";
  return md;
}

std::string TriadImportSummaryMarkdown(const Plan& plan, const TriadImportResult& r) {
  std::string md = "# Import into plan " + MarkdownCode(plan.path) + "\n\nLog " + MarkdownCode(r.path) + ": " +
                   std::to_string(r.rows) + " rows, SHA-256 " +
                   MarkdownCode(r.record.raw.empty() ? std::string("-") : r.record.raw.front().sha256) +
                   "; stations " +
                   (r.by_station_column ? "from its station column"
                                        : "found as plateaus of the largest gyro rate (no encoder needed)") +
                   ".\n\n| station | start [s] | end [s] | rows | x [deg/s] | y [deg/s] | z [deg/s] | "
                   "commanded [deg/s] |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const TriadImportedStation& s : r.stations) {
    const Station& st = plan.stations[s.station];
    md += "| " + MarkdownText(st.id) + " | " + Cell(s.t_start_s, "%.3f") + " | " + Cell(s.t_end_s, "%.3f") + " | " +
          std::to_string(s.end - s.begin) + " | " + Cell(s.mean_deg_s(0), "%.5f") + " | " +
          Cell(s.mean_deg_s(1), "%.5f") + " | " + Cell(s.mean_deg_s(2), "%.5f") + " | " +
          Cell(st.table_rate_deg_s, "%.6g") + " |\n";
  }
  if (!r.saturation.empty()) {
    md += "\nSaturated (fit refuses these stations unless they are left out):\n\n";
    for (const SaturationRun& run : r.saturation)
      md += "- " + MarkdownText(SaturationNote(run)) + " (`--exclude " + MarkdownText(run.label) + "`)\n";
  }
  return md;
}

}  // namespace gyrocal
