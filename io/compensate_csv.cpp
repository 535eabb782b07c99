#include "io/compensate_csv.h"

#include <algorithm>
#include <deque>
#include <filesystem>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "calib/error.h"
#include "calib/model.h"
#include "io/number.h"
#include "io/progress.h"
#include "calib/output_kind.h"

namespace gyrocal {

bool CompensateOptions::IsValid(std::string* why) const {
  if (!(dTdt_window_s > 0)) {
    *why = "the dT/dt window must be positive";
    return false;
  }
  if (S0_arcsec_per_pulse && !(*S0_arcsec_per_pulse > 0)) {
    *why = "S0_arcsec_per_pulse must be positive";
    return false;
  }
  return true;
}

namespace {

struct PendingRow {
  std::string text;          // the raw line
  size_t out_begin = 0, out_end = 0;  // the output field inside text
  std::vector<std::string> comments;  // comment lines just before it
  int64_t segment = 0;       // station run it belongs to
  std::string station;       // its id, when the data has a station column
  double t_s = 0, temp_C = 0, value = 0;
};

// Least-squares slope of temp over time for rows in a sliding window, with
// sums kept relative to a fixed time origin.
struct SlopeWindow {
  long double n = 0, st = 0, stt = 0, sy = 0, sty = 0;
  double t0 = 0;
  void Add(const PendingRow& r, int sign) {
    const long double t = r.t_s - t0;
    n += sign;
    st += sign * t;
    stt += sign * t * t;
    sy += sign * static_cast<long double>(r.temp_C);
    sty += sign * t * r.temp_C;
  }
  double Slope_C_per_s() const {
    const long double den = n * stt - st * st;
    if (n < 2 || den <= 0) return 0.0;
    return static_cast<double>((n * sty - st * sy) / den);
  }
};

}  // namespace

CompensateSummary CompensateCsv(const Spec& spec, const std::string& data_path, const std::string& out_path,
                                const CompensateOptions& options, const std::string& provenance_comment) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  DataReader data(data_path);
  const CsvReader& reader = data.csv();
  const DataColumns& cols = data.columns();
  const bool increment = InfoOf(cols.output_kind).increment;
  if (cols.output_kind == OutputKind::kPulses && !options.S0_arcsec_per_pulse)
    throw Error(data_path, 0, "pulses data needs the pulse size: give --plan or --S0-arcsec-per-pulse");
  const double S0 = options.S0_arcsec_per_pulse.value_or(1.0);
  const ModelBlocks blocks = spec.Blocks();
  const double half_window_s = 0.5 * options.dTdt_window_s;

  AtomicOutput out(out_path);
  std::string buf;
  for (const auto& c : reader.leading_comments()) buf += c + "\n";
  if (!provenance_comment.empty()) buf += "# " + provenance_comment + "\n";
  for (size_t i = 0; i < reader.header().size(); ++i) buf += (i ? "," : "") + reader.header()[i];
  buf += "\n";

  std::deque<PendingRow> rows;  // from the window's left edge to the last row read
  int64_t base = 0;             // global index of rows.front()
  int64_t emit = 0, left = 0, right = 0;  // global indices: next to emit, window [left, right)
  SlopeWindow win;
  int64_t removed_since_rebuild = 0;
  std::string last_station;
  bool seen_station = false;
  int64_t segment = 0;
  bool eof = false;
  double prev_emitted_t = 0;
  CompensateSummary summary;
  int64_t last_summary_segment = -1;
  summary.had_temperature = cols.temp >= 0;
  ModelConditions cond;
  cond.full_scale_deg_h = spec.FullScale_deg_h();
  std::error_code size_error;
  Progress progress("compensate", static_cast<int64_t>(std::filesystem::file_size(data_path, size_error)));

  auto at = [&](int64_t g) -> PendingRow& { return rows[static_cast<size_t>(g - base)]; };
  DataRow row;
  auto read_one = [&]() -> bool {
    if (!data.Next(&row)) return false;
    PendingRow r;
    r.t_s = row.time_s;
    r.value = row.output;
    r.temp_C = cols.temp >= 0 ? row.temp_C : spec.T_ref_C;
    if (cols.station >= 0) {
      const std::string_view s = row.station;
      if (!seen_station || s != last_station) {
        if (!options.known_stations.empty() &&
            std::find(options.known_stations.begin(), options.known_stations.end(), s) ==
                options.known_stations.end())
          throw Error(data_path, static_cast<int>(reader.line()),
                      "station '" + std::string(s) + "' is not in the plan");
        if (seen_station) ++segment;
        seen_station = true;
        last_station = std::string(s);
      }
      r.station = last_station;
    }
    r.segment = segment;
    r.text = std::string(reader.Line());
    const std::string_view f = row.output_text;
    r.out_begin = static_cast<size_t>(f.data() - reader.Line().data());
    r.out_end = r.out_begin + f.size();
    r.comments = reader.comments();
    rows.push_back(std::move(r));
    return true;
  };

  auto rebuild = [&]() {
    win = SlopeWindow{};
    win.t0 = at(emit).t_s;
    for (int64_t g = left; g < right; ++g) win.Add(at(g), +1);
    removed_since_rebuild = 0;
  };

  for (;;) {
    // Read until the window of `emit` is complete on the right.
    while (!eof) {
      const int64_t last = base + static_cast<int64_t>(rows.size()) - 1;
      if (last >= emit && (at(last).segment != at(emit).segment || at(last).t_s > at(emit).t_s + half_window_s))
        break;
      if (!read_one()) eof = true;
    }
    const int64_t end = base + static_cast<int64_t>(rows.size());
    if (emit >= end) break;
    PendingRow& e = at(emit);
    // Window bounds for e.
    if (right < emit) right = emit;
    if (left < emit && (at(left).segment != e.segment)) {
      // New station: start the window afresh.
      left = right = emit;
      rebuild();
    }
    while (right < end && at(right).segment == e.segment && at(right).t_s <= e.t_s + half_window_s)
      win.Add(at(right++), +1);
    while (left < emit && (at(left).segment != e.segment || at(left).t_s < e.t_s - half_window_s)) {
      win.Add(at(left++), -1);
      ++removed_since_rebuild;
    }
    if (removed_since_rebuild > 4 * (right - left) + 1024) rebuild();

    // Sample interval for increments: to the previous row, or to the next for
    // the first row.
    double dt_s = 0;
    if (increment) {
      if (emit > 0) {
        dt_s = e.t_s - prev_emitted_t;
      } else if (emit + 1 < end) {
        dt_s = at(emit + 1).t_s - e.t_s;
      } else {
        throw Error(data_path, 0, "one row of increments: the sample interval cannot be known");
      }
    }
    cond.dT_C = e.temp_C - spec.T_ref_C;
    cond.dTdt_C_per_min = cols.temp >= 0 ? 60.0 * win.Slope_C_per_s() : 0.0;
    const double w_out_deg_h = OutputToRate_deg_h(cols.output_kind, e.value, dt_s, S0);
    const double i_hat_deg_h = CompensateRate_deg_h(blocks.sf, blocks.bias, w_out_deg_h, cond);
    if (summary.stations.empty() || e.segment != last_summary_segment) {
      summary.stations.push_back({cols.station >= 0 ? e.station : std::string(), 0, 0, 0});
      last_summary_segment = e.segment;
    }
    auto& ss = summary.stations.back();
    ++ss.rows;
    ss.sum_raw_deg_h += w_out_deg_h;
    ss.sum_compensated_deg_h += i_hat_deg_h;
    for (const auto& c : e.comments) buf += c + "\n";
    buf.append(e.text, 0, e.out_begin);
    AppendDouble(&buf, RateToOutput(cols.output_kind, i_hat_deg_h, dt_s, S0));
    buf.append(e.text, e.out_end, std::string::npos);
    buf += '\n';
    if (buf.size() > (1 << 20)) {
      out.Write(buf);
      buf.clear();
      progress.Update(reader.bytes_read());
    }
    prev_emitted_t = e.t_s;
    ++emit;
    ++summary.rows;
    // Drop rows that are emitted and left of the window.
    while (base < left && base < emit) {
      rows.pop_front();
      ++base;
    }
  }
  if (summary.rows == 0) throw Error(data_path, 0, "no data rows");
  out.Write(buf);
  progress.Finish();
  out.Commit();
  return summary;
}

}  // namespace gyrocal
