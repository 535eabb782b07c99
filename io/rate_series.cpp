#include "io/rate_series.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "calib/error.h"
#include "io/number.h"
#include "calib/units.h"
#include "calib/output_kind.h"
#include "calib/time_checks.h"

namespace gyrocal {

namespace {

// One run of consecutive rows of one station (or of the whole file without a
// station column).
struct Run {
  std::string station;
  int64_t first = 0, count = 0;  // indices into the chunk's samples
  int64_t first_line = 0;        // line within the chunk
  double t_first = 0, t_last = 0;
  double min_step = INFINITY, max_step = -INFINITY;  // between its rows
  double MeanInterval() const { return (t_last - t_first) / static_cast<double>(count - 1); }
  // A step within [0.5, 1.5] of the mean interval (with two rows or more).
  bool Fits(double step) const { return step >= 0.5 * MeanInterval() && step <= 1.5 * MeanInterval(); }
  bool Even() const { return count < 2 || (Fits(min_step) && Fits(max_step)); }
};

// What is read from one piece of the file: its samples go to out[0 ..
// room), and end up at `at` in the series' storage.
struct Chunk {
  double* out = nullptr;
  int64_t room = 0;
  int64_t n = 0;  // samples written
  int64_t at = 0;
  std::vector<Run> runs;
  int64_t lines = 0;  // lines read in the chunk
  bool failed = false;
};

// Reads the rows of `data` into runs, each with the range of its steps.
// Runs of plain rows come in batches; the first row of a run and any row
// the batch path doubts come one by one. An error only marks the chunk
// failed: ReadRateSeries then finds the file's first error itself.
void ReadChunk(DataBatchReader& data, Chunk* out) {
  try {
    const DataColumns& cols = data.columns();
    constexpr int64_t kBatch = 2048;
    double time_s[kBatch];
    DataRow row;
    for (;;) {
      const int64_t max = std::min(kBatch, out->room - out->n);
      const int64_t k =
          out->runs.empty() || max == 0
              ? 0
              : static_cast<int64_t>(data.NextBatch(time_s, out->out + out->n, out->runs.back().station, max));
      if (k > 0) {
        // The batch is of the current run.
        Run& r = out->runs.back();
        double t_last = r.t_last, lo = r.min_step, hi = r.max_step;
        for (int64_t i = 0; i < k; ++i) {
          const double step = time_s[i] - t_last;
          lo = std::min(lo, step);
          hi = std::max(hi, step);
          t_last = time_s[i];
        }
        r.t_last = t_last;
        r.min_step = lo;
        r.max_step = hi;
        r.count += k;
        out->n += k;
        continue;
      }
      if (!data.Next(&row)) break;
      // The room is a bound on the rows the piece can hold (see ReadRateSeries).
      if (out->n == out->room) throw Error(data.csv().path(), 0, "more rows than the file's size allows");
      const bool new_run = out->runs.empty() || (cols.station >= 0 && row.station != out->runs.back().station);
      if (new_run) {
        Run r;
        r.station = std::string(row.station);
        r.first = out->n;
        r.first_line = data.csv().line();
        r.t_first = row.time_s;
        out->runs.push_back(r);
      } else {
        Run& r = out->runs.back();
        const double step = row.time_s - r.t_last;
        r.min_step = std::min(r.min_step, step);
        r.max_step = std::max(r.max_step, step);
      }
      Run& r = out->runs.back();
      r.t_last = row.time_s;
      ++r.count;
      out->out[out->n++] = row.output;
    }
    out->lines = data.csv().line();
  } catch (const Error&) {
    out->failed = true;
  }
}

// The file's first error, found by reading it again row by row: a row
// DataReader refuses (as a single reading would have met it), or else the
// first step of a run outside [0.5, 1.5] of that run's mean interval
// (`runs`, in file order, are then the file's runs). Only called when
// there is one.
[[noreturn]] void ThrowFirstError(const std::string& path, const std::string& axis, const std::vector<Run>& runs,
                                  size_t only_run = SIZE_MAX) {
  DataBatchReader data(path, {}, axis);  // a triad's gyro column, as the first reading took it
  const bool stations = data.columns().station >= 0;
  DataRow row;
  std::optional<Error> uneven;
  size_t k = 0;
  std::string station;
  double t_last = 0;
  bool first = true;
  while (data.Next(&row)) {
    if (!first && stations && row.station != station) ++k;
    if (!uneven && !first && (!stations || row.station == station) && k < runs.size() && runs[k].count >= 2 &&
        (only_run == SIZE_MAX || k == only_run)) {
      const double step = row.time_s - t_last;
      if (!runs[k].Fits(step))
        uneven = Error(path, static_cast<int>(data.csv().line()),
                       "uneven sampling: step " + MessageNumber(step) + " s where the mean interval is " +
                           MessageNumber(runs[k].MeanInterval()) + " s (Allan analysis needs evenly spaced samples)");
    }
    station = std::string(row.station);
    t_last = row.time_s;
    first = false;
  }
  if (uneven) throw *uneven;
  throw Error(path, 0, "the file changed while it was read");
}

// The first line start at or after byte pos (at most end).
int64_t LineStart(const std::string& path, int64_t pos, int64_t end) {
  if (pos <= 0) return 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return end;
  std::fseek(f, static_cast<long>(pos - 1), SEEK_SET);  // from the byte before: a line start is right after '\n'
  int c;
  while ((c = std::fgetc(f)) != EOF && c != '\n') ++pos;
  std::fclose(f);
  return std::min(pos, end);
}

// A row holds a time and an output of one character at least, a comma
// between fields and a newline (but the last): bytes bound the rows.
int64_t RowsIn(const DataBatchReader& whole, int64_t bytes) {
  const int64_t min_row = static_cast<int64_t>(whole.csv().header().size()) + 2;
  return std::max<int64_t>(0, bytes + 1) / min_row + 1;
}

// Where the rows go: the first half of the data rows in pieces (cuts, in
// file order), the second half from `split`, and their samples in one array
// from the middle out.
struct Layout {
  int64_t data_begin = 0, split = 0, size = 0;
  std::vector<int64_t> cuts;  // the first half's pieces: [cuts[k], cuts[k + 1])
  size_t n_first = 0;
  int64_t middle = 0, second_room = 0;  // samples below and above the middle
  int64_t header_lines = 0;
};

Layout PlanLayout(const std::string& path, const DataBatchReader& whole, int64_t piece_bytes) {
  Layout l;
  std::error_code ec;
  l.size = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  l.data_begin = whole.csv().bytes_read();
  l.header_lines = whole.csv().line();
  // The first half also copies its pieces' samples (from cache): it is made
  // a little shorter, so that the threads end together.
  constexpr double kFirstShare = 0.485;
  l.split = (!ec && l.size - l.data_begin > piece_bytes / 2)
                ? LineStart(path, l.data_begin + static_cast<int64_t>((l.size - l.data_begin) * kFirstShare), l.size)
                : l.size;
  l.cuts = {l.data_begin};
  while (l.split - l.cuts.back() > piece_bytes + piece_bytes / 2)
    l.cuts.push_back(LineStart(path, l.cuts.back() + piece_bytes, l.split));
  l.cuts.push_back(l.split);
  l.n_first = l.cuts.size() - 1;
  l.middle = RowsIn(whole, l.split - l.data_begin);
  l.second_room = l.split < l.size ? RowsIn(whole, l.size - l.split) : 0;
  return l;
}

// Reads the first half's pieces from the last to the first, each piece's
// samples copied below those of the piece after it, ending at the middle.
void ReadFirstHalf(const DataBatchReader& whole, const Layout& l, Samples* storage, std::vector<Chunk>* chunks) {
  int64_t room = 0;
  for (size_t k = 0; k < l.n_first; ++k) room = std::max(room, RowsIn(whole, l.cuts[k + 1] - l.cuts[k]));
  Samples staging;
  ResizeLarge(&staging, static_cast<size_t>(room));
  DataBatchReader reader(whole, l.cuts[l.n_first - 1], l.cuts[l.n_first]);
  int64_t end = l.middle;
  for (size_t k = l.n_first; k-- > 0;) {
    if (k + 1 < l.n_first) reader.Restart(l.cuts[k], l.cuts[k + 1]);
    Chunk& c = (*chunks)[k];
    c.out = staging.data();
    c.room = room;
    ReadChunk(reader, &c);
    // The bytes bound the rows (a file that changes under the reader
    // aside: then the pieces may hold more, and are not placed).
    if (c.n > end) {
      c.failed = true;
      c.n = 0;
    }
    end -= c.n;
    c.at = end;
    std::memcpy(storage->data() + end, staging.data(), static_cast<size_t>(c.n) * sizeof(double));
  }
}

// Two threads read the two halves of the data rows (a big file is mostly
// number parsing); small files are read in one. The samples go straight to
// their place in one array, from the middle out, so no thread needs to know
// how many rows the other has, and no sample is moved once read.
std::vector<Chunk> ReadPieces(const DataBatchReader& whole, const Layout& l, Samples* storage) {
  std::vector<Chunk> chunks(l.n_first + (l.split < l.size ? 1 : 0));
  ResizeLarge(storage, static_cast<size_t>(l.middle + l.second_room + 1));  // + 1: the phase's last point
  std::thread t;
  struct JoinOnExit {  // also when this thread throws
    std::thread& t;
    ~JoinOnExit() {
      if (t.joinable()) t.join();
    }
  } join_on_exit{t};
  if (l.split < l.size) {
    Chunk& c = chunks.back();
    c.out = storage->data() + l.middle;
    c.at = l.middle;
    c.room = l.second_room;
    t = std::thread([&whole, &c, &l] {
      try {
        DataBatchReader reader(whole, l.split, l.size);
        ReadChunk(reader, &c);
      } catch (const Error&) {
        c.failed = true;  // (the file cannot be opened again: found again below)
      }
    });
  }
  ReadFirstHalf(whole, l, storage, &chunks);
  if (t.joinable()) t.join();
  return chunks;
}

// The pieces in file order as one list of runs, a run going on across
// pieces when its station does. False when a piece failed or a time does
// not advance across a seam.
bool JoinRuns(const std::vector<Chunk>& chunks, int64_t header_lines, std::vector<Run>* runs) {
  const int64_t base = chunks.front().at;  // where the series starts in storage
  bool fine = true;
  int64_t lines_before = header_lines;
  for (const Chunk& c : chunks) {
    fine = fine && !c.failed;
    for (Run r : c.runs) {
      r.first += c.at - base;
      r.first_line += lines_before;
      if (!runs->empty()) fine = fine && r.t_first > runs->back().t_last;
      if (!runs->empty() && runs->back().station == r.station) {
        Run& prev = runs->back();
        const double seam = r.t_first - prev.t_last;
        prev.min_step = std::min({prev.min_step, seam, r.min_step});
        prev.max_step = std::max({prev.max_step, seam, r.max_step});
        prev.count += r.count;
        prev.t_last = r.t_last;
      } else {
        runs->push_back(r);
      }
    }
    lines_before += c.lines;
  }
  return fine;
}

// The run of `station`, or the file's only one.
const Run& ChooseRun(const std::string& path, const std::vector<Run>& runs,
                     const std::vector<std::string>& stations, const std::optional<std::string>& station) {
  auto all_ids = [&] {
    std::string all;
    for (const auto& id : stations) all += (all.empty() ? "" : ", ") + id;
    return all;
  };
  const Run* chosen = nullptr;
  if (station) {
    for (const Run& r : runs) {
      if (r.station != *station) continue;
      if (chosen) throw Error(path, static_cast<int>(r.first_line), "station '" + *station + "' appears twice");
      chosen = &r;
    }
    if (!chosen) throw Error(path, 0, "no station '" + *station + "' in the file (stations: " + all_ids() + ")");
  } else {
    if (stations.size() > 1)
      throw Error(path, 0, "the file holds " + std::to_string(stations.size()) + " stations (" + all_ids() +
                               "): choose one with --station");
    if (runs.empty()) throw Error(path, 0, "no data rows");
    chosen = &runs.front();
  }
  if (chosen->count < 3) throw Error(path, 0, "fewer than 3 samples: no Allan deviation");
  return *chosen;
}

// A DAQ's drops: missing samples filled in, up to this many in a row.
constexpr int64_t kMaxBridgedInARow = 10;

// The run's rows read again, one by one, with each gap of up to
// kMaxBridgedInARow missing samples filled by linear interpolation between
// the samples either side of it. False when a step is not a whole number of
// intervals (uneven sampling) or a gap is longer: those stay errors.
bool BridgeGaps(const std::string& path, const std::string& axis, const std::optional<std::string>& station,
                RateSeries* s, Samples* filled, int64_t* bridged) {
  DataReader data(path, {}, axis);
  DataRow row;
  std::vector<double> t, y;
  while (data.Next(&row)) {
    if (station && row.station != *station) {
      if (!t.empty()) break;
      continue;
    }
    t.push_back(row.time_s);
    y.push_back(row.output);
  }
  if (t.size() < 3) return false;
  std::vector<double> steps(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double dt = steps[steps.size() / 2];
  filled->clear();
  filled->push_back(y[0]);
  *bridged = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double step = t[i] - t[i - 1];
    const int64_t k = std::llround(step / dt);
    if (k < 1 || std::abs(step - k * dt) > 0.25 * dt || k - 1 > kMaxBridgedInARow) return false;
    for (int64_t j = 1; j < k; ++j) filled->push_back(y[i - 1] + (y[i] - y[i - 1]) * j / k);
    *bridged += k - 1;
    filled->push_back(y[i]);
  }
  s->tau0_s = dt;
  return true;
}

// The sample interval of a whole number of hertz exactly; increments (angle
// or pulses per sample) as deg/s.
void FinishSeries(OutputKind kind, std::optional<double> S0_arcsec_per_pulse, double* x, size_t n, double* tau0_s) {
  const double fs = 1.0 / *tau0_s;
  if (std::abs(fs - std::round(fs)) < 1e-6 * fs) *tau0_s = 1.0 / std::round(fs);
  if (InfoOf(kind).increment) {
    const double f = kind == OutputKind::kPulses ? units::ArcsecToDeg(S0_arcsec_per_pulse.value_or(1.0)) : 1.0;
    for (size_t i = 0; i < n; ++i) x[i] = x[i] * f / *tau0_s;
  }
}

void SetUnit(OutputKind kind, RateSeries* s) {
  switch (kind) {
    case OutputKind::kRateDegH: s->unit = "deg_h"; s->to_deg_h = 1.0; break;
    case OutputKind::kRateRadS: s->unit = "rad_s"; s->to_deg_h = units::RadSToDegH(1.0); break;
    default: s->unit = "deg_s"; s->to_deg_h = units::DegSToDegH(1.0); break;  // increments become deg/s
  }
}

// A sample no gyro gives (1e300 in a field) would reach the Allan analysis
// as an infinite variance (it gave "0 fitted taus"): refused at its line,
// as the table-log readers refuse it. The samples are the chosen run's, in
// file order from its first line (bridged gaps move a line by at most the
// samples filled in before it).
void RefuseImpossibleSamples(const std::string& path, const RateSeries& s) {
  const SeriesView x = s.rate();
  for (size_t i = 0; i < s.size(); ++i) {
    const double rate_deg_h = x[i] * s.to_deg_h;
    if (std::abs(rate_deg_h) <= kBeyondAnyGyro_deg_h) continue;
    throw Error(path, static_cast<int>(s.first_line + static_cast<int64_t>(i)),
                "a rate of " + MessageNumber(rate_deg_h) + " deg/h: beyond any gyro's range (1e15 deg/h): a corrupt "
                "field" + (s.bridged_samples ? " (the line is within the few filled-in gaps' samples before it)" : ""));
  }
}

}  // namespace

RateSeries ReadRateSeries(const std::string& path, const std::optional<std::string>& station,
                          std::optional<double> S0_arcsec_per_pulse, int64_t piece_bytes,
                          std::optional<double> time_per_s, const std::string& axis) {
  DataBatchReader whole(path, {}, axis);
  const DataColumns& cols = whole.columns();
  if (station && cols.station < 0) throw Error(path, 0, "--station given, but the file has no 'station' column");
  if (cols.output_kind == OutputKind::kPulses && !S0_arcsec_per_pulse)
    throw Error(path, 0, "pulses data needs the pulse size (--S0-arcsec-per-pulse)");
  RateSeries s;
  SetUnit(cols.output_kind, &s);
  const Layout layout = PlanLayout(path, whole, piece_bytes);
  Samples storage;
  const std::vector<Chunk> chunks = ReadPieces(whole, layout, &storage);
  // Any error (a bad row, a time that does not advance across a seam, an
  // uneven step in the chosen run) is found by reading the file again, so
  // that it is the one a single reading would report first.
  std::vector<Run> runs;
  if (!JoinRuns(chunks, layout.header_lines, &runs)) ThrowFirstError(path, axis, runs);
  if (cols.station >= 0)
    for (const Run& r : runs)
      if (std::find(s.stations.begin(), s.stations.end(), r.station) == s.stations.end()) s.stations.push_back(r.station);
  const Run& chosen = ChooseRun(path, runs, s.stations, station);
  // Only the analysed station must be evenly sampled: a drop in another
  // station of the file is not this analysis' concern. Its own few drops
  // are bridged.
  s.first_line = chosen.first_line;
  if (!chosen.Even()) {
    Samples filled;
    if (!BridgeGaps(path, axis, station, &s, &filled, &s.bridged_samples))
      ThrowFirstError(path, axis, runs, static_cast<size_t>(&chosen - runs.data()));
    s.size_ = filled.size();
    filled.push_back(0.0);  // the phase's last point
    s.storage_ = std::move(filled);
    s.begin_ = 0;
  } else {
    s.storage_ = std::move(storage);
    s.begin_ = static_cast<size_t>(chunks.front().at + chosen.first);
    s.size_ = static_cast<size_t>(chosen.count);
    s.tau0_s = (chosen.t_last - chosen.t_first) / (chosen.count - 1);
  }
  if (time_per_s)
    s.tau0_s /= *time_per_s;  // the user's word for the column's unit
  else
    CheckNotMillisecondsWithoutRate(path, chosen.first_line, s.tau0_s, chosen.t_first, chosen.t_last);
  FinishSeries(cols.output_kind, S0_arcsec_per_pulse, s.storage_.data() + s.begin_, s.size_, &s.tau0_s);
  RefuseImpossibleSamples(path, s);
  return s;
}

}  // namespace gyrocal
