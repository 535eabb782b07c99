#include "io/log_import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <future>
#include <mutex>
#include <thread>

#include "calib/error.h"
#include "calib/plausibility.h"
#include "calib/samples.h"
#include "calib/units.h"
#include "io/number.h"
#include "io/sha256.h"
#include "io/spec_sections_json.h"

namespace gyrocal {

namespace {

// The signal the plateaus are found in, deg/s, per block: the measured table
// rate, or the gyro output itself.
std::vector<double> StillSignal(const RawLog& log, double S0_arcsec_per_pulse) {
  std::vector<double> x;
  const double dt = log.sample_interval_s;
  for (const LogBlock& b : log.blocks) {
    const double n = static_cast<double>(b.samples);
    x.push_back(log.has_table_rate ? b.sum_table_rate_deg_s / n
                                   : units::DegHToDegS(OutputToRate_deg_h(log.output_kind, b.sum_output / n, dt,
                                                                          S0_arcsec_per_pulse)));
  }
  return x;
}

bool PlanHasSetpoints(const Plan& plan) {
  for (const Station& st : plan.stations)
    if (st.temp_C != plan.stations.front().temp_C) return true;
  return false;
}

// Every plateau found, with the station it was taken for.
std::string PlateauList(const Plan& plan, const ImportResult& r) {
  std::string out;
  for (const auto& u : r.plateaus)
    out += "\n  " + r.logs[u.log].path + ": " + MessageNumber(u.plateau.t_begin_s) + " .. " + MessageNumber(u.plateau.t_end_s) +
           " s, mean " + MessageNumber(u.plateau.mean) + " deg/s" +
           (u.plateau.station >= 0 ? " (" + plan.stations[u.plateau.station].id + ")" : " (no station)");
  return out.empty() ? " none" : out;
}

// How many plan stations the plateaus match as they are, and with every
// rate negated: more of the latter means the log's table (or gyro) counts
// the other way.
struct SignMatches {
  int as_is = 0, negated = 0;
  bool OtherWay() const { return negated > as_is; }
};
SignMatches MatchesBySign(const Plan& plan, const std::vector<Plateau>& found, const MatchOptions& o) {
  Plan flipped = plan;
  for (Station& st : flipped.stations) st.table_rate_deg_s *= -1;
  std::vector<Plateau> as_is = found, negated = found;
  for (Plateau& p : as_is) p.station = -1;
  for (Plateau& p : negated) p.station = -1;
  const int n = static_cast<int>(plan.stations.size());
  return {MatchStations(plan, 0, n, o, &as_is), MatchStations(flipped, 0, n, o, &negated)};
}

std::string SignHint(bool other_way, bool of_table_rate) {
  if (!other_way) return "";
  return std::string("; the log's rates match the plan's with the other sign: a ") +
         (of_table_rate ? "table" : "gyro") + " counting the other way? use -NAME in --columns (sign)";
}

// A station over the blocks [begin, end) of a log.
ImportedStation Span(const RawLog& log, size_t which, int station, int64_t begin, int64_t end) {
  ImportedStation s;
  s.station = station;
  s.log = which;
  s.begin = begin;
  s.end = end;
  s.t_start_s = log.blocks[begin].t_first_s;
  s.t_end_s = log.blocks[end - 1].t_last_s;
  double rate = 0, temp = 0;
  for (int64_t i = begin; i < end; ++i) {
    const LogBlock& b = log.blocks[i];
    s.samples += b.samples;
    rate += b.sum_table_rate_deg_s;
    temp += b.sum_temp_C;
    s.missing += b.missing_inside + (i > begin ? b.missing_before : 0);
  }
  if (log.has_table_rate) s.table_rate_deg_s = rate / static_cast<double>(s.samples);
  if (log.has_temp) s.temp_C = temp / static_cast<double>(s.samples);
  return s;
}

// The stations of a log with a station column, by name, in plan order.
void StationsByColumn(const Plan& plan, const RawLog& log, size_t which, int* next, ImportResult* r) {
  size_t i = 0;
  while (i < log.blocks.size()) {
    size_t j = i;
    while (j < log.blocks.size() && log.blocks[j].station_name == log.blocks[i].station_name) ++j;
    const std::string& name = log.station_names[log.blocks[i].station_name];
    const int si = plan.FindStation(name);
    if (si < 0)
      throw Error(log.path, static_cast<int>(log.blocks[i].first_line),
                  "station '" + name + "' is not in the plan " + plan.path);
    r->stations.push_back(Span(log, which, si, static_cast<int64_t>(i), static_cast<int64_t>(j)));
    *next = std::max(*next, si + 1);
    i = j;
  }
}

void StationsByPlateaus(const Plan& plan, const RawLog& log, size_t which, int* next, ImportResult* r) {
  const std::vector<double> x = StillSignal(log, plan.S0_arcsec_per_pulse.value_or(1.0));
  std::vector<double> t;
  for (const LogBlock& b : log.blocks) t.push_back(0.5 * (b.t_first_s + b.t_last_s));
  const double block_s = (log.blocks.back().t_last_s - log.blocks.front().t_first_s) / static_cast<double>(log.blocks.size());
  const int smooth = std::max(1, static_cast<int>(std::lround(0.25 / std::max(block_s, 1e-9))));
  const double noise = DifferenceNoise(x) / std::sqrt(static_cast<double>(smooth));
  double shortest = INFINITY;
  for (const Station& st : plan.stations) shortest = std::min(shortest, st.duration_s);
  std::vector<Plateau> plateaus =
      FindPlateaus(t, x, std::max(1.0, 0.4 * shortest), std::max(log.has_table_rate ? 0.02 : 0.05, 6.0 * noise),
                   log.has_table_rate ? 1e-3 : 2e-3, smooth);
  for (Plateau& p : plateaus) {
    double temp = 0, n = 0;
    for (int64_t i = p.begin; i < p.end; ++i) {
      temp += log.blocks[i].sum_temp_C;
      n += static_cast<double>(log.blocks[i].samples);
    }
    p.temp_C = temp / n;
  }
  MatchOptions o;
  o.of_table_rate = log.has_table_rate;
  o.match_temperature = log.has_temp && PlanHasSetpoints(plan);
  r->of_table_rate = o.of_table_rate;
  const SignMatches by_sign = MatchesBySign(plan, plateaus, o);
  r->other_way = r->other_way || by_sign.OtherWay();
  const int matched = MatchStations(plan, *next, static_cast<int>(plan.stations.size()), o, &plateaus);
  for (const Plateau& p : plateaus) r->plateaus.push_back({which, p});
  if (by_sign.OtherWay())  // this log, not a later one that then lacks its stations
    throw Error(log.path, 0,
                "its plateaus match " + std::to_string(by_sign.negated) + " of the plan's stations with every rate "
                    "negated, " + std::to_string(by_sign.as_is) + " as they are" + SignHint(true, o.of_table_rate) +
                    "; plateaus found:" + PlateauList(plan, *r));
  r->plateaus.resize(r->plateaus.size() - plateaus.size());
  for (const Plateau& p : plateaus) {
    r->plateaus.push_back({which, p});
    if (p.station >= 0)
      r->stations.push_back(Span(log, which, p.station, p.begin, p.end));
    else
      r->unmatched.push_back({which, p});
  }
  if (matched == 0 && *next < static_cast<int>(plan.stations.size())) {
    const Station& st = plan.stations[*next];
    std::vector<double> means, planned;
    for (const Plateau& p : plateaus) means.push_back(p.mean);
    for (const Station& other : plan.stations) planned.push_back(other.table_rate_deg_s);
    throw Error(log.path, 0,
                "no plateau matches station '" + st.id + "' (" + MessageNumber(st.table_rate_deg_s) + " deg/s for " +
                    MessageNumber(st.duration_s) + " s)" + UnitSlipClause(means, planned) +
                    "; plateaus found:" + PlateauList(plan, *r));
  }
  *next += matched;
}

}  // namespace

ImportResult ImportLogs(const Plan& plan, const std::vector<std::string>& paths,
                        const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax) {
  ImportResult r;
  r.mapping = mapping;
  r.syntax = syntax;
  int next = 0;  // the first plan station not yet found
  double last_t = -INFINITY;
  for (size_t k = 0; k < paths.size(); ++k) {
    auto hash = std::async(std::launch::async, Sha256OfFile, paths[k]);  // beside the scan
    r.logs.push_back(ScanRawLog(paths[k], mapping, syntax));
    r.sha256.push_back(hash.get());
    const RawLog& log = r.logs.back();
    if (log.has_station)
      StationsByColumn(plan, log, k, &next, &r);
    else
      StationsByPlateaus(plan, log, k, &next, &r);
    // Times must increase through the canonical file: a log whose clock
    // starts again is moved on past the one before.
    const double first = log.blocks.front().t_first_s;
    r.time_offset_s.push_back(first > last_t ? 0.0 : last_t + 1.0 - first);
    last_t = log.blocks.back().t_last_s + r.time_offset_s.back();
  }
  std::vector<int> found(plan.stations.size(), 0);
  for (const auto& s : r.stations) ++found[s.station];
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    if (found[si] == 1) continue;
    const Station& st = plan.stations[si];
    throw Error(paths.back(), 0,
                "station '" + st.id + "' (" + MessageNumber(st.table_rate_deg_s) + " deg/s for " + MessageNumber(st.duration_s) +
                    " s) is " + (found[si] == 0 ? "not in the logs" : "found twice") +
                    SignHint(r.other_way, r.of_table_rate) +
                    "; plateaus found:" + PlateauList(plan, r));
  }
  return r;  // in the logs' order, which is the plan's
}

namespace {

struct CanonicalColumns {
  bool temp = false, table = false;
  bool chamber = false;  // temp_chamber_C, after temp_C
  bool values = false;  // written from their values, not copied as the logs wrote them
  OutputKind kind = OutputKind::kRateDegS;
};

// Scaled fields, or a decimal comma, are written from their values.
bool Rewritten(const ImportResult& r) { return HasScale(r.mapping) || !r.syntax.Plain(); }
RawRead ReadMode(const ImportResult& r) { return Rewritten(r) ? RawRead::kValues : RawRead::kTexts; }

CanonicalColumns ColumnsOf(const ImportResult& r) {
  CanonicalColumns c;
  c.values = Rewritten(r);
  c.temp = std::all_of(r.logs.begin(), r.logs.end(), [](const RawLog& l) { return l.has_temp; });
  c.table = std::all_of(r.logs.begin(), r.logs.end(), [](const RawLog& l) { return l.has_table_rate; });
  c.chamber = std::all_of(r.logs.begin(), r.logs.end(), [](const RawLog& l) { return l.has_chamber_temp; });
  c.kind = r.logs.front().output_kind;
  for (const RawLog& l : r.logs)
    if (l.output_kind != c.kind) throw Error(l.path, 0, "an output column of another kind than the first log's");
  return c;
}

// The most a row may need (the fields' lengths aside).
constexpr size_t kRowSlack = 128;

// The row's fields are copied as the log wrote them (checked by the scan);
// the time is put in s by moving its decimal point (or, for a log moved on
// in time, computed), and an encoder's rate is computed. Writes at p, with
// room for kRowSlack plus the fields' and the id's lengths; returns the end.
// A row from its values (in canonical units), shortest round trip.
char* WriteValues(const RawSample& x, double offset_s, const std::string& id, const CanonicalColumns& c, char* p) {
  p = WriteDouble(x.time_s + offset_s, p);
  *p++ = ',';
  p = CopyShortText(id.data(), id.size(), p);
  *p++ = ',';
  p = WriteDouble(x.output, p);
  if (c.temp) {
    *p++ = ',';
    p = WriteDouble(x.temp_C, p);
  }
  if (c.chamber) {
    *p++ = ',';
    p = WriteDouble(x.temp_chamber_C, p);
  }
  if (c.table) {
    *p++ = ',';
    p = WriteDouble(x.table_rate_deg_s, p);
  }
  *p++ = '\n';
  return p;
}

char* WriteRow(const RawSample& x, const RawTexts& f, const RawLogReader& reader, double offset_s,
               const std::string& id, const CanonicalColumns& c, char* p) {
  if (c.values) return WriteValues(x, offset_s, id, c, p);
  char* shifted = offset_s != 0 || f.time.negate ? nullptr : WriteDecimalShifted(f.time.text, reader.time_decimals(), p);
  if (shifted) {
    p = shifted;
  } else {
    double t = 0;
    ParseDouble(f.time.text, &t);
    p = WriteDouble((f.time.negate ? -t : t) / reader.time_per_s() + offset_s, p);
  }
  *p++ = ',';
  p = CopyShortText(id.data(), id.size(), p);
  *p++ = ',';
  p = WriteField(f.output, p);
  if (c.temp) {
    *p++ = ',';
    p = WriteField(f.temp_C, p);
  }
  if (c.chamber) {
    *p++ = ',';
    p = WriteField(f.temp_chamber_C, p);
  }
  if (c.table) {
    *p++ = ',';
    p = reader.has_encoder_angle() ? WriteDouble(x.table_rate_deg_s, p) : WriteField(f.table_rate_deg_s, p);
  }
  *p++ = '\n';
  return p;
}

size_t RowRoom(const RawTexts& f, const std::string& id) {
  return 2 * kRowSlack + id.size() + 2 * f.time.text.size() + f.output.text.size() + f.temp_C.text.size() +
         f.temp_chamber_C.text.size() + f.table_rate_deg_s.text.size();
}

// A station's data rows in its log: [first, last].
struct RowSpan {
  int64_t first = 0, last = 0;
  const std::string* id = nullptr;
};

// Text made row by row in a buffer that grows as needed; aligned apart
// from another thread's buffer (no shared cache line).
struct alignas(64) TextBuffer {
  std::vector<char> bytes;
  size_t used = 0;
  char* Room(size_t n) {
    if (bytes.size() < used + n) bytes.resize(std::max(2 * bytes.size(), used + n));
    return bytes.data() + used;
  }
  void Used(char* end) { used = static_cast<size_t>(end - bytes.data()); }
  std::string_view view() const { return std::string_view(bytes.data(), used); }
};

// Fills pieces of about 1 MB and hands each to `write` on a second thread,
// one at a time and in order, while the next is being filled: the write (a
// copy into the page cache) overlaps the formatting.
class PipelinedWriter {
 public:
  explicit PipelinedWriter(const std::function<void(std::string_view)>& write) : write_(write) {}
  // Room for `bytes` more at the returned pointer; Used() says how many were written.
  char* Room(size_t bytes) { return filling_.Room(bytes); }
  void Used(char* end) {
    filling_.Used(end);
    if (filling_.used < kPiece) return;
    if (writing_.valid()) writing_.get();  // rethrows a failed write
    std::swap(filling_, written_);
    writing_ = std::async(std::launch::async, [this] { write_(written_.view()); });
    filling_.used = 0;
  }
  void Append(std::string_view text) { Used(std::copy(text.begin(), text.end(), Room(text.size()))); }
  // Everything handed over is written: `write` may be called directly.
  void Finish() {
    if (writing_.valid()) writing_.get();
    if (filling_.used > 0) write_(filling_.view());
    filling_.used = 0;
  }
  const std::function<void(std::string_view)>& write() const { return write_; }

 private:
  static constexpr size_t kPiece = size_t{1} << 20;
  const std::function<void(std::string_view)>& write_;
  TextBuffer filling_, written_;
  std::future<void> writing_;  // its destructor waits, so no write outlives the writer
};

// A log's rows by their ordinal: for a log with an encoder angle, whose
// rates need the rows around, read in one stream.
void WriteRowsInOrder(const Plan& plan, const ImportResult& r, size_t which, const CanonicalColumns& c,
                      PipelinedWriter* out) {
  const RawLog& log = r.logs[which];
  std::vector<RowSpan> spans;
  for (const ImportedStation& s : r.stations)
    if (s.log == which)
      spans.push_back({log.blocks[s.begin].first_row,
                       log.blocks[s.end - 1].first_row + log.blocks[s.end - 1].samples - 1,
                       &plan.stations[s.station].id});
  std::sort(spans.begin(), spans.end(), [](const RowSpan& a, const RowSpan& b) { return a.first < b.first; });
  RawLogReader reader(log.path, r.mapping, r.syntax, ReadMode(r));
  RawSample x;
  RawTexts f;
  size_t k = 0;
  for (int64_t row = 0; k < spans.size() && reader.Next(&x, &f); ++row) {
    while (k < spans.size() && row > spans[k].last) ++k;
    if (k == spans.size() || row < spans[k].first) continue;
    const std::string& id = *spans[k].id;
    out->Used(WriteRow(x, f, reader, r.time_offset_s[which], id, c, out->Room(RowRoom(f, id))));
  }
}

// Bytes [begin, end) of a log, all in one station.
struct Chunk {
  int64_t begin = 0, end = 0;
  const std::string* id = nullptr;
};

// The stations' rows as byte ranges of the log, cut at block starts into
// pieces of about 4 MB, in file order.
std::vector<Chunk> ChunksOf(const Plan& plan, const ImportResult& r, size_t which, int64_t piece_bytes) {
  const RawLog& log = r.logs[which];
  std::vector<Chunk> out;
  for (const ImportedStation& s : r.stations) {
    if (s.log != which) continue;
    int64_t begin = log.blocks[s.begin].first_offset;
    for (int64_t i = s.begin; i < s.end; ++i) {
      const size_t after = static_cast<size_t>(i) + 1;
      const int64_t next = after < log.blocks.size() ? log.blocks[after].first_offset : log.bytes;
      if (i + 1 == s.end || next - begin >= piece_bytes) {
        out.push_back({begin, next, &plan.stations[s.station].id});
        begin = next;
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Chunk& a, const Chunk& b) { return a.begin < b.begin; });
  return out;
}

void FormatChunk(RawLogReader* reader, const Chunk& chunk, double offset_s, const CanonicalColumns& c,
                 TextBuffer* out) {
  reader->Restart(chunk.begin, chunk.end);
  out->used = 0;
  RawSample x;
  RawTexts f;
  while (reader->Next(&x, &f))
    out->Used(WriteRow(x, f, *reader, offset_s, *chunk.id, c, out->Room(RowRoom(f, *chunk.id))));
}

// Chunks formatted by two threads, each taking the next one not yet taken,
// into a ring of kSlots buffers, and written in file order by the calling
// thread as each is ready: no thread waits for its partner's chunk, only
// for a free buffer. The first error (a failed write) stops all of them and
// is rethrown.
class OrderedChunkWriter {
 public:
  OrderedChunkWriter(const std::vector<Chunk>& chunks, const std::function<void(std::string_view)>& write)
      : chunks_(chunks), write_(write), done_(chunks.size(), 0) {}
  template <typename Format>  // Format(reader, chunk, buffer)
  void Run(RawLogReader* first, RawLogReader* second, const Format& format) {
    auto work = [&](RawLogReader* reader) {
      for (size_t i; Take(&i);) Finish(i, [&] { format(reader, chunks_[i], &text_[i % kSlots]); });
    };
    std::thread a(work, first), b(work, second);
    for (size_t i = 0; i < chunks_.size() && WaitFor(i); ++i)
      Finish(i, [&] { write_(text_[i % kSlots].view()); }, /*written=*/true);
    a.join();
    b.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr size_t kSlots = 4;
  // The next chunk to format, once its buffer's chunk before is written.
  bool Take(size_t* i) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return error_ || next_ >= chunks_.size() || next_ < written_ + kSlots; });
    if (error_ || next_ >= chunks_.size()) return false;
    *i = next_++;
    return true;
  }
  bool WaitFor(size_t i) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return error_ || done_[i]; });
    return !error_;
  }
  template <typename Step>
  void Finish(size_t i, const Step& step, bool written = false) {
    std::exception_ptr failed;
    try {
      step();
    } catch (...) {
      failed = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (failed && !error_) error_ = failed;
      if (written) written_ = i + 1;
      else done_[i] = 1;
    }
    cv_.notify_all();
  }
  const std::vector<Chunk>& chunks_;
  const std::function<void(std::string_view)>& write_;
  TextBuffer text_[kSlots];
  std::vector<char> done_;  // formatted, by chunk
  size_t next_ = 0, written_ = 0;
  std::exception_ptr error_;
  std::mutex mu_;
  std::condition_variable cv_;
};

// A log's stations, in pieces formatted on two threads and written in file
// order on the calling one.
void WriteChunks(const Plan& plan, const ImportResult& r, size_t which, const CanonicalColumns& c,
                 int64_t piece_bytes, PipelinedWriter* out) {
  const std::vector<Chunk> chunks = ChunksOf(plan, r, which, piece_bytes);
  RawLogReader whole(r.logs[which].path, r.mapping, r.syntax, ReadMode(r));
  RawLogReader first(whole, 0), second(whole, 0);
  const double offset_s = r.time_offset_s[which];
  out->Finish();
  OrderedChunkWriter writer(chunks, out->write());
  writer.Run(&first, &second, [&](RawLogReader* reader, const Chunk& chunk, TextBuffer* text) {
    FormatChunk(reader, chunk, offset_s, c, text);
  });
}

// One log's rows inside its stations, streamed.
void WriteLogStations(const Plan& plan, const ImportResult& r, size_t which, const CanonicalColumns& c,
                      int64_t piece_bytes, PipelinedWriter* out) {
  if (r.logs[which].has_encoder_angle)
    WriteRowsInOrder(plan, r, which, c, out);
  else
    WriteChunks(plan, r, which, c, piece_bytes, out);
}

}  // namespace

namespace {

std::string SyntaxText(char d, char decimal, int64_t header_line) {
  return std::string("delimiter '") + (d == '\t' ? "tab" : d == ' ' ? "space" : std::string(1, d)) + "', decimal '" +
         decimal + "', header on line " + std::to_string(header_line);
}

std::string ColumnsText(const std::vector<ColumnMapping>& mapping) {
  std::string out;
  for (const ColumnMapping& m : mapping)
    out += (out.empty() ? "" : ",") + m.canonical + "=" + (m.negate ? "-" : "") + m.source;
  return out;
}

constexpr const char* kImportCommentKey = "gyrocal-import: ";

}  // namespace

ImportRecord ImportRecordOfLogs(std::vector<ImportRecord::RawFile> raw, const std::vector<ColumnMapping>& mapping,
                                char delimiter, char decimal, int64_t header_line) {
  ImportRecord record;
  record.raw = std::move(raw);
  record.columns = ColumnsText(mapping);
  for (const ColumnMapping& m : mapping)
    if (OutputKindFromColumn(BaseOutputColumn(m.canonical)) && !m.scale_text.empty()) {
      record.output_scale = m.scale_value;
      record.output_scale_unit = m.scale_unit;
      record.output_zero = m.zero;
    }
  record.syntax = SyntaxText(delimiter, decimal, header_line);
  return record;
}

ImportRecord ImportRecordOf(const ImportResult& r) {
  std::vector<ImportRecord::RawFile> raw;
  for (size_t k = 0; k < r.logs.size(); ++k)
    raw.push_back({r.logs[k].path, k < r.sha256.size() ? r.sha256[k] : "", r.logs[k].rows});
  if (!r.logs.empty())
    return ImportRecordOfLogs(std::move(raw), r.mapping, r.logs.front().delimiter, r.syntax.decimal,
                              r.logs.front().header_line);
  ImportRecord record = ImportRecordOfLogs(std::move(raw), r.mapping, ',', '.', 0);
  record.syntax.clear();  // no log, no syntax read
  return record;
}

std::string ImportRecordComment(const ImportRecord& record) {
  return kImportCommentKey + ImportRecordToJson(record).dump();
}

std::optional<ImportRecord> ImportRecordFromComment(const std::string& comment) {
  std::string_view c = comment;
  while (!c.empty() && (c.front() == '#' || c.front() == ' ')) c.remove_prefix(1);
  if (c.substr(0, std::strlen(kImportCommentKey)) != kImportCommentKey) return std::nullopt;
  c.remove_prefix(std::strlen(kImportCommentKey));
  const auto j = nlohmann::ordered_json::parse(c, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return ImportRecordFromJson(j);
}

void WriteCanonicalCsv(const Plan& plan, const ImportResult& r, const std::string& provenance_comment,
                       const std::function<void(std::string_view)>& write, int64_t piece_bytes) {
  const CanonicalColumns c = ColumnsOf(r);
  PipelinedWriter out(write);
  if (!provenance_comment.empty()) out.Append("# " + provenance_comment + "\n");
  out.Append("# " + ImportRecordComment(ImportRecordOf(r)) + "\n");
  out.Append(std::string("time_s,station,") + InfoOf(c.kind).column + (c.temp ? ",temp_C" : "") +
             (c.chamber ? ",temp_chamber_C" : "") + (c.table ? ",table_rate_deg_s" : "") + "\n");
  for (size_t k = 0; k < r.logs.size(); ++k) WriteLogStations(plan, r, k, c, piece_bytes, &out);
  out.Finish();
}

std::string CanonicalCsv(const Plan& plan, const ImportResult& r, const std::string& provenance_comment) {
  std::string all;
  WriteCanonicalCsv(plan, r, provenance_comment, [&](std::string_view piece) { all += piece; });
  return all;
}

}  // namespace gyrocal
