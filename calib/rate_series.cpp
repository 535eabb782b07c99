#include "calib/rate_series.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "calib/csv.h"
#include "calib/error.h"
#include "calib/number.h"
#include "calib/units.h"

namespace gyrocal {

void ReserveLarge(std::vector<double>* v, size_t n) {
  v->reserve(n);
  const size_t huge = size_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data() + v->capacity())) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

namespace {

// One run of consecutive rows of one station (or of the whole file without a
// station column).
struct Run {
  std::string station;
  int64_t first = 0, count = 0;  // indices into the chunk's rates
  int64_t first_line = 0;        // line within the chunk
  double t_first = 0, t_last = 0;
};

// What one thread reads from its part of the file.
struct Chunk {
  std::vector<double> rate;
  std::vector<Run> runs;
  int64_t lines = 0;  // lines read in the chunk (for error lines of the next)
  std::optional<Error> error;
  int64_t error_local_line = 0;
};

// A step of `step` s after a run of `count` samples spanning [t_first,
// t_last] must be within half an interval of the run's mean interval.
void CheckStep(const std::string& path, int64_t line, double step, int64_t count, double t_first, double t_last) {
  const double tau0 = count >= 2 ? (t_last - t_first) / (count - 1) : step;
  if (step > 1.5 * tau0 || step < 0.5 * tau0)
    throw Error(path, static_cast<int>(line),
                "uneven sampling: step " + FormatDouble(step) + " s where the interval is " + FormatDouble(tau0) +
                    " s (Allan analysis needs evenly spaced samples)");
}

// The step check for the next sample of run r at t_s: the exact check
// (CheckStep, which divides) only near or past its limits.
inline void CheckNextStep(const std::string& path, int64_t line, double t_s, int64_t count, double t_first,
                          double t_last) {
  const double step = t_s - t_last, span = t_last - t_first;
  const double scaled = step * static_cast<double>(count - 1);
  if (count < 2 || !(scaled < 1.49 * span && scaled > 0.51 * span))
    CheckStep(path, line, step, count, t_first, t_last);
}

// Reads the rows of `data`, checking even spacing within each station run
// (a gap between stations is allowed). Runs of plain rows come in batches;
// the first row of a run and any row the batch path doubts come one by one.
void ReadChunk(DataReader& data, size_t reserve, Chunk* out) {
  try {
    const DataColumns& cols = data.columns();
    const std::string& path = data.csv().path();
    ReserveLarge(&out->rate, reserve);
    constexpr size_t kBatch = 2048;
    double time_s[kBatch], rate[kBatch];
    DataRow row;
    for (;;) {
      const size_t k = out->runs.empty() ? 0 : data.NextBatch(time_s, rate, out->runs.back().station, kBatch);
      if (k > 0) {
        // The batch is of the current run, its rows on consecutive lines.
        Run& r = out->runs.back();
        const int64_t line0 = data.csv().line() - static_cast<int64_t>(k) + 1;
        double t_last = r.t_last;
        int64_t count = r.count;
        for (size_t i = 0; i < k; ++i) {
          CheckNextStep(path, line0 + static_cast<int64_t>(i), time_s[i], count, r.t_first, t_last);
          t_last = time_s[i];
          ++count;
        }
        r.t_last = t_last;
        r.count = count;
        out->rate.insert(out->rate.end(), rate, rate + k);
        continue;
      }
      if (!data.Next(&row)) break;
      const bool new_run = out->runs.empty() || (cols.station >= 0 && row.station != out->runs.back().station);
      if (new_run) {
        Run r;
        r.station = std::string(row.station);
        r.first = static_cast<int64_t>(out->rate.size());
        r.first_line = data.csv().line();
        r.t_first = row.time_s;
        out->runs.push_back(r);
      } else {
        const Run& r = out->runs.back();
        CheckNextStep(path, data.csv().line(), row.time_s, r.count, r.t_first, r.t_last);
      }
      Run& r = out->runs.back();
      r.t_last = row.time_s;
      ++r.count;
      out->rate.push_back(row.output);
    }
    out->lines = data.csv().line();
  } catch (const Error& e) {
    out->error = e;
    out->error_local_line = e.line();
  }
}

// Where to split [begin, end) of the file: the first line start at or after
// the middle.
int64_t SplitPoint(const std::string& path, int64_t begin, int64_t end) {
  const int64_t mid = begin + (end - begin) / 2;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return end;
  std::fseek(f, static_cast<long>(mid), SEEK_SET);
  int64_t pos = mid;
  int c;
  while ((c = std::fgetc(f)) != EOF) {
    ++pos;
    if (c == '\n') break;
  }
  std::fclose(f);
  return std::min(pos, end);
}

}  // namespace

RateSeries ReadRateSeries(const std::string& path, const std::optional<std::string>& station,
                          std::optional<double> S0_arcsec_per_pulse) {
  DataReader whole(path);
  const DataColumns& cols = whole.columns();
  if (station && cols.station < 0) throw Error(path, 0, "--station given, but the file has no 'station' column");
  if (cols.output_kind == OutputKind::kPulses && !S0_arcsec_per_pulse)
    throw Error(path, 0, "pulses data needs the pulse size (--S0-arcsec-per-pulse)");
  RateSeries s;
  switch (cols.output_kind) {
    case OutputKind::kRateDegH: s.unit = "deg_h"; s.to_deg_h = 1.0; break;
    case OutputKind::kRateRadS: s.unit = "rad_s"; s.to_deg_h = units::RadSToDegH(1.0); break;
    default: s.unit = "deg_s"; s.to_deg_h = 3600.0; break;
  }
  // Two threads read the two halves of the data rows (a big file is mostly
  // number parsing); small files are read in one.
  std::error_code ec;
  const int64_t size = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  const int64_t data_begin = whole.csv().bytes_read();
  const int64_t header_lines = whole.csv().line();
  const int64_t split = (!ec && size - data_begin > (int64_t{8} << 20)) ? SplitPoint(path, data_begin, size) : size;
  // Room for every row at once: the bytes over the shortest possible row
  // (one character a field) bound the count; pages are only touched as used.
  const size_t per_row = std::max<size_t>(2, whole.csv().header().size() * 2);
  Chunk first, second;
  DataReader a(whole, data_begin, split);
  std::optional<DataReader> b;
  if (split < size) b.emplace(whole, split, size);
  std::thread t;
  if (b) t = std::thread([&] { ReadChunk(*b, static_cast<size_t>(size - split) / per_row + 16, &second); });
  ReadChunk(a, static_cast<size_t>(split - data_begin) / per_row + 16, &first);
  if (t.joinable()) t.join();
  if (first.error)
    throw Error(path, static_cast<int>(first.error_local_line + header_lines), first.error->problem());
  if (second.error)
    throw Error(path, static_cast<int>(second.error_local_line + header_lines + first.lines), second.error->problem());

  // One series: the second chunk after the first, its first run joined to the
  // first chunk's last when the station continues.
  for (Run& r : second.runs) {
    r.first += static_cast<int64_t>(first.rate.size());
    r.first_line += first.lines;
  }
  std::vector<Run> runs = first.runs;
  for (const Run& r : second.runs) {
    if (!runs.empty() && runs.back().station == r.station) {
      Run& prev = runs.back();
      CheckStep(path, r.first_line + header_lines, r.t_first - prev.t_last, prev.count, prev.t_first, prev.t_last);
      prev.count += r.count;
      prev.t_last = r.t_last;
    } else {
      runs.push_back(r);
    }
  }
  std::vector<double> rate = std::move(first.rate);
  rate.insert(rate.end(), second.rate.begin(), second.rate.end());
  std::vector<double>().swap(second.rate);
  if (cols.station >= 0)
    for (const Run& r : runs)
      if (std::find(s.stations.begin(), s.stations.end(), r.station) == s.stations.end()) s.stations.push_back(r.station);
  auto all_ids = [&] {
    std::string all;
    for (const auto& id : s.stations) all += (all.empty() ? "" : ", ") + id;
    return all;
  };
  const Run* chosen = nullptr;
  if (station) {
    for (const Run& r : runs) {
      if (r.station != *station) continue;
      if (chosen) throw Error(path, static_cast<int>(r.first_line + header_lines), "station '" + *station + "' appears twice");
      chosen = &r;
    }
    if (!chosen) throw Error(path, 0, "no station '" + *station + "' in the file (stations: " + all_ids() + ")");
  } else {
    if (s.stations.size() > 1)
      throw Error(path, 0, "the file holds " + std::to_string(s.stations.size()) + " stations (" + all_ids() +
                               "): choose one with --station");
    if (runs.empty()) throw Error(path, 0, "no data rows");
    chosen = &runs.front();
  }
  if (chosen->count < 3) throw Error(path, 0, "fewer than 3 samples: no Allan deviation");
  s.first_line = chosen->first_line + header_lines;
  if (chosen->first == 0 && chosen->count == static_cast<int64_t>(rate.size())) {
    s.rate = std::move(rate);
  } else {
    s.rate.assign(rate.begin() + chosen->first, rate.begin() + chosen->first + chosen->count);
  }
  s.tau0_s = (chosen->t_last - chosen->t_first) / (chosen->count - 1);
  // A sample rate of a whole number of hertz: take its exact interval.
  const double fs = 1.0 / s.tau0_s;
  if (std::abs(fs - std::round(fs)) < 1e-6 * fs) s.tau0_s = 1.0 / std::round(fs);
  if (InfoOf(cols.output_kind).increment) {  // angle or pulses per sample -> deg/s
    const double f = cols.output_kind == OutputKind::kPulses ? units::ArcsecToDeg(S0_arcsec_per_pulse.value_or(1.0)) : 1.0;
    for (double& v : s.rate) v = v * f / s.tau0_s;
  }
  return s;
}

}  // namespace gyrocal
