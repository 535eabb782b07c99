#include "io/csv.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <algorithm>
#include <cstring>

#include <fast_float/fast_float.h>

#include "io/decimal.h"
#include "io/delimiter_index.h"
#include "calib/error.h"
#include "io/number.h"
#include "calib/units.h"

namespace gyrocal {

namespace {
// The field [p, e) as a finite number. Plain decimals by the fast path,
// anything else by fast_float.
__attribute__((noinline)) bool ParseOtherField(const char* p, const char* e, double* v) {
  const auto r = fast_float::from_chars(p, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}
inline bool ParseFiniteField(const char* p, const char* e, double* v) {
  return ParsePlainDecimal(p, e, v) || ParseOtherField(p, e, v);
}
constexpr size_t kBlock = 1 << 20;  // 1 MiB reads (fresh memory is slow to touch on some machines)
}

CsvReader::CsvReader(std::string path, std::function<void(const char*, size_t)> on_block)
    : path_(std::move(path)), on_block_(std::move(on_block)) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(path_, 0, std::string("cannot open file: ") + std::strerror(errno));
  // A small file gets a small buffer (it grows for a very long line).
  struct stat st {};
  const bool regular = ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode);
  Reserve(regular ? std::min<size_t>(kBlock, std::max<size_t>(4096, static_cast<size_t>(st.st_size) + 1)) : kBlock);
#ifdef POSIX_FADV_SEQUENTIAL
  ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  std::string_view line;
  for (;;) {
    if (!NextLine(&line)) throw Error(path_, 0, "file is empty: no header row");
    if (line_ == 1) DropByteOrderMark(&line);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.front() == '#') {
      leading_comments_.emplace_back(line);
      continue;
    }
    break;
  }
  Split(line);
  for (auto f : fields_) {
    while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
    while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
    if (f.empty()) throw Error(path_, static_cast<int>(line_), "header has an empty column name");
    for (const auto& h : header_)
      if (h == f) throw Error(path_, static_cast<int>(line_), "header names column '" + h + "' twice");
    header_.emplace_back(f);
  }
}

CsvReader::CsvReader(const CsvReader& whole, int64_t begin, int64_t end)
    : path_(whole.path_), offset_(begin), end_offset_(end), header_(whole.header_) {
  Reserve(kBlock);
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(path_, 0, std::string("cannot open file: ") + std::strerror(errno));
}

void CsvReader::Restart(int64_t begin, int64_t end) {
  offset_ = begin;
  end_offset_ = end;
  begin_ = end_ = kFront;
  eof_ = false;
  index_valid_ = false;
  line_ = 0;
  bytes_consumed_ = 0;
  comments_.clear();
  line_text_ = {};
}

CsvReader::~CsvReader() = default;

void CsvReader::Reserve(size_t usable) {
  // The number parser may read a little before a field and past the last
  // byte of a line.
  static_assert(kFront >= kDecimalReadBehind, "room before the data for the number parser");
  buf_.resize(kFront + usable + kDecimalReadAhead);
  cap_ = kFront + usable;
}

CsvReader::Fd::~Fd() {
  if (fd >= 0) ::close(fd);
}

int CsvReader::Column(std::string_view name) const {
  for (size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

void ThrowRowWithoutLineEnd(const std::string& path, int64_t line) {
  throw Error(path, static_cast<int>(line),
              "the last row has no line end: a file cut short (a copy, or a logger stopped mid-write) ends so, and "
              "its last field may be cut; if the row is whole, end the file with a newline");
}

void RefuseTimeBeyondAnyClock(const std::string& path, int64_t line, double time, std::string_view as_written) {
  if (std::abs(time) <= kBeyondAnyClock) return;
  throw Error(path, static_cast<int>(line),
              "time " + QuotedField(as_written) + " (" + MessageNumber(time) +
                  "): beyond any log's clock (1e19, past Unix time in ns): a corrupt field");
}

// A row that is whole needs only its newline; a comment, a blank or the
// header alone passes.
void CsvReader::RefuseCutLastRow(std::string_view line) const {
  std::string_view text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text.empty() || text.front() == '#' || header_.empty()) return;
  ThrowRowWithoutLineEnd(path_, line_ + 1);
}

bool CsvReader::NextLine(std::string_view* out) {
  for (;;) {
    const char* start = buf_.data() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    if (nl) {
      const size_t len = static_cast<const char*>(nl) - start;
      *out = std::string_view(start, len);
      begin_ += len + 1;
      bytes_consumed_ += len + 1;
      ++line_;
      return true;
    }
    if (eof_) {
      if (begin_ == end_) return false;
      *out = std::string_view(start, end_ - begin_);  // last line without newline
      RefuseCutLastRow(*out);
      bytes_consumed_ += end_ - begin_;
      begin_ = end_;
      ++line_;
      return true;
    }
    // Move the partial line to the front and read more.
    const size_t rest = end_ - begin_;
    if (begin_ > kFront) std::memmove(buf_.data() + kFront, start, rest);
    index_valid_ = false;  // the bytes moved
    begin_ = kFront;
    end_ = kFront + rest;
    if (end_ == cap_) Reserve(2 * (cap_ - kFront));  // a very long line
    size_t want = cap_ - end_;
    if (end_offset_ >= 0) want = static_cast<size_t>(std::min<int64_t>(want, std::max<int64_t>(0, end_offset_ - offset_)));
    const ssize_t n = want == 0 ? 0 : ::pread(fd_, buf_.data() + end_, want, offset_);
    if (n < 0) throw Error(path_, static_cast<int>(line_ + 1), std::string("read error: ") + std::strerror(errno));
    if (n == 0) eof_ = true;
    if (n > 0) offset_ += n;
    if (n > 0 && on_block_) on_block_(buf_.data() + end_, static_cast<size_t>(n));
    end_ += static_cast<size_t>(n);
  }
}

void CsvReader::Split(std::string_view line) {
  fields_.clear();
  size_t pos = 0;
  for (;;) {
    const void* comma = std::memchr(line.data() + pos, ',', line.size() - pos);
    if (!comma) {
      fields_.push_back(line.substr(pos));
      return;
    }
    const size_t at = static_cast<const char*>(comma) - line.data();
    fields_.push_back(line.substr(pos, at - pos));
    pos = at + 1;
  }
}

bool CsvReader::SkipToDataLine(std::string_view* out) {
  if (!comments_.empty()) comments_.clear();
  std::string_view line;
  for (;;) {
    if (!NextLine(&line)) return false;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.front() == '#') {
      comments_.emplace_back(line);
      continue;
    }
    break;
  }
  line_text_ = line;
  *out = line;
  return true;
}

void CsvReader::IndexDelimiters() {
  di_ = 0;
  if (delim_room_ < DelimiterIndexRoom(cap_)) {
    delim_room_ = DelimiterIndexRoom(cap_);
    delim_.reset(new uint32_t[delim_room_]);
  }
  delim_n_ = gyrocal::IndexDelimiters(buf_.data(), begin_, end_, ',', delim_.get());
  index_valid_ = true;
}

// The indexed row at pos, its delimiters from delim_[di] on, when it is a
// plain data line (no comment, blank, '\r' or odd field count) and
// field(f, first, last) accepts each field: the start of the next row, or 0.
template <typename OnField>
size_t CsvReader::PlainRowAt(size_t pos, size_t di, const OnField& field) const {
  const size_t n_cols = header_.size();
  if (di + n_cols > delim_n_) return 0;
  const char* base = buf_.data();
  const char first = base[pos];
  if (first == '#' || first == '\n' || first == '\r') return 0;
  const uint32_t* d = delim_.get() + di;
  size_t start = pos;
  for (size_t f = 0; f < n_cols; ++f) {
    const size_t end = d[f];
    if (base[end] != (f + 1 < n_cols ? ',' : '\n') || !field(f, base + start, base + end)) return 0;
    start = end + 1;
  }
  if (base[start - 2] == '\r') return 0;  // a CRLF line: the general path trims it
  return start;
}

void CsvReader::ConsumeRows(size_t next, size_t last_row, int64_t rows) {
  line_text_ = std::string_view(buf_.data() + last_row, next - 1 - last_row);
  bytes_consumed_ += static_cast<int64_t>(next - begin_);
  begin_ = next;
  di_ += static_cast<size_t>(rows) * header_.size();
  line_ += rows;
  if (!comments_.empty()) comments_.clear();
}

// The fast path of NextColumns: the row at begin_ when it is plain and its
// wanted numbers parse. The field ends come from the delimiter index, so
// each number is parsed without waiting for the one before. False leaves
// everything as it was, for the general path.
bool CsvReader::FastRow(double* numbers, std::string_view* texts) {
  if (!index_valid_ || begin_ >= end_) return false;
  while (di_ < delim_n_ && delim_[di_] < begin_) ++di_;
  const size_t next = PlainRowAt(begin_, di_, [&](size_t f, const char* first, const char* last) {
    const int kind = kind_[f];
    if (kind & 1) {
      double v;
      if (!ParseFiniteField(first, last, &v)) return false;
      numbers[num_slot_[f]] = v;
    }
    if (kind & 2) texts[text_slot_[f]] = std::string_view(first, last - first);
    return true;
  });
  if (next == 0) return false;
  ConsumeRows(next, begin_, 1);
  return true;
}

bool CsvReader::EnsureIndex() {
  if (index_valid_ && di_ < delim_n_) return true;
  // Rebuilt once the buffer holds a new complete line.
  const bool have_line = begin_ < end_ && end_ <= UINT32_MAX && std::memchr(buf_.data() + begin_, '\n', end_ - begin_);
  if (have_line) IndexDelimiters();
  return have_line;
}

size_t CsvReader::NextPlainRows(const PlainRows& spec, double* const* out, double* last, std::string_view text,
                                size_t max) {
  const size_t n_cols = header_.size();
  if (plain_for_ != &spec) {
    plain_slot_.assign(n_cols, -1);
    for (size_t k = 0; k < spec.numeric.size(); ++k) plain_slot_[spec.numeric[k]] = static_cast<int>(k);
    if (spec.same_text >= 0) plain_slot_[spec.same_text] = -2;
    plain_for_ = &spec;
  }
  if (max == 0 || !EnsureIndex()) return 0;
  while (di_ < delim_n_ && delim_[di_] < begin_) ++di_;
  const int* slot = plain_slot_.data();
  const int inc = last ? spec.increasing : -1;
  double prev = last ? *last : 0;
  size_t rows = 0, pos = begin_, row_start = begin_;
  while (rows < max) {
    const size_t next = PlainRowAt(pos, di_ + rows * n_cols, [&](size_t f, const char* first, const char* last_c) {
      const int k = slot[f];
      if (k >= 0) {
        double v = 0;
        const bool ok = ParseFiniteField(first, last_c, &v);
        out[k][rows] = v;
        return ok;
      }
      return k != -2 || std::string_view(first, last_c - first) == text;
    });
    if (next == 0) break;
    if (inc >= 0) {
      const double t = out[inc][rows];
      if (!(t > prev) || !(std::abs(t) <= kBeyondAnyClock)) break;  // the general path's caller reports it
      prev = t;
    }
    row_start = pos;
    pos = next;
    ++rows;
  }
  if (rows == 0) return 0;
  if (inc >= 0) *last = prev;
  ConsumeRows(pos, row_start, static_cast<int64_t>(rows));
  return rows;
}

bool CsvReader::NextColumns(const Columns& want, double* numbers, std::string_view* texts) {
  if (kind_for_ != &want) {
    kind_.assign(header_.size(), 0);
    num_slot_.assign(header_.size(), 0);
    text_slot_.assign(header_.size(), 0);
    for (size_t k = 0; k < want.numeric.size(); ++k) {
      kind_[want.numeric[k]] |= 1;
      num_slot_[want.numeric[k]] = static_cast<int>(k);
    }
    for (size_t k = 0; k < want.text.size(); ++k) {
      kind_[want.text[k]] |= 2;
      text_slot_[want.text[k]] = static_cast<int>(k);
    }
    kind_for_ = &want;
  }
  if (FastRow(numbers, texts)) return true;
  // The index rebuilt once the buffer holds a new complete line, then the
  // general path.
  if ((!index_valid_ || di_ >= delim_n_) && EnsureIndex() && FastRow(numbers, texts)) return true;
  std::string_view line;
  if (!SkipToDataLine(&line)) return false;
  const char* p = line.data();
  const char* const e = p + line.size();
  const size_t n_cols = header_.size();
  size_t field = 0;
  bool ok = true;
  for (;;) {
    const int kind = field < n_cols ? kind_[field] : 0;
    const void* c = std::memchr(p, ',', e - p);
    const char* q = c ? static_cast<const char*>(c) : e;
    if (kind & 1) {
      double v;
      if (!ParseFiniteField(p, q, &v)) {
        ok = false;
        break;
      }
      numbers[num_slot_[field]] = v;
    }
    if (kind & 2) texts[text_slot_[field]] = std::string_view(p, q - p);
    p = q;
    ++field;
    if (p == e) break;
    ++p;  // the comma (a trailing one: an empty last field, read like any)
  }
  if (ok && field == n_cols) return true;
  // The general path: splits, and throws the same errors as Next + Number.
  Split(line);
  if (fields_.size() != n_cols)
    throw Error(path_, static_cast<int>(line_),
                "row has " + std::to_string(fields_.size()) + " fields, the header has " + std::to_string(n_cols));
  for (size_t k = 0; k < want.numeric.size(); ++k) numbers[k] = Number(want.numeric[k]);
  for (size_t k = 0; k < want.text.size(); ++k) texts[k] = fields_[want.text[k]];
  return true;
}

bool CsvReader::Next() {
  std::string_view line;
  if (!SkipToDataLine(&line)) return false;
  Split(line);
  if (fields_.size() != header_.size())
    throw Error(path_, static_cast<int>(line_),
                "row has " + std::to_string(fields_.size()) + " fields, the header has " +
                    std::to_string(header_.size()));
  return true;
}

double CsvReader::Number(int i) const {
  double x = 0.0;
  if (!ParseDouble(fields_[i], &x))
    throw Error(path_, static_cast<int>(line_),
                "column '" + header_[i] + "': " + QuotedField(fields_[i]) + " is not a number");
  if (!std::isfinite(x))
    throw Error(path_, static_cast<int>(line_),
                "column '" + header_[i] + "': " + QuotedField(fields_[i]) + " is not finite");
  return x;
}

std::string AxisColumn(const std::string& column, const std::string& axis) {
  if (axis.empty()) return column;
  const size_t us = column.find('_');
  if (us == std::string::npos) return column + "_" + axis;  // pulses -> pulses_x
  return column.substr(0, us) + "_" + axis + column.substr(us);  // rate_deg_s -> rate_x_deg_s
}

namespace {

// A header read as one column that holds another delimiter: a lab's log, not
// the canonical comma-separated file.
std::string DelimiterHint(const std::vector<std::string>& header) {
  if (header.size() != 1) return "";
  for (const char d : {';', '\t', ' ', '|'})
    if (header[0].find(d) != std::string::npos)
      return std::string(": the header is one column holding '") + (d == '\t' ? "\\t" : std::string(1, d)) +
             "'; gyrocal's data files are comma-separated (gyrocal import --delimiter converts a lab's log)";
  return "";
}

}  // namespace

DataColumns FindDataColumns(const CsvReader& r, const std::string& axis) {
  DataColumns c;
  c.time = r.Column("time_s");
  if (c.time < 0) throw Error(r.path(), 0, "no 'time_s' column in the header" + DelimiterHint(r.header()));
  std::string found;
  for (const auto& k : kOutputKinds) {
    const std::string column = AxisColumn(k.column, axis);
    const int i = r.Column(column);
    if (i < 0) continue;
    if (c.output >= 0)
      throw Error(r.path(), 0, "more than one output column: '" + found + "' and '" + column + "'");
    c.output = i;
    c.output_kind = k.kind;
    found = column;
  }
  if (c.output < 0 && axis.empty()) {
    // A triad's log read as one gyro's: say which column set it has.
    bool triad = false;
    for (const auto& k : kOutputKinds) triad = triad || r.Column(AxisColumn(k.column, "x")) >= 0;
    throw Error(r.path(), 0,
                std::string("no output column: expected one of rate_deg_s, rate_deg_h, rate_rad_s, dtheta_deg, "
                            "pulses") +
                    (triad ? "; this is a triad's log (rate_x_..., rate_y_..., rate_z_...): name the gyro (allan "
                             "--gyro x|y|z) or fit it with a triad's plan"
                           : ""));
  }
  if (c.output < 0)
    throw Error(r.path(), 0, "no output column for gyro " + axis + ": expected one of " +
                                 AxisColumn("rate_deg_s", axis) + ", " + AxisColumn("rate_deg_h", axis) + ", " +
                                 AxisColumn("rate_rad_s", axis) + ", " + AxisColumn("dtheta_deg", axis) + ", " +
                                 AxisColumn("pulses", axis) + " (a triad's data)");
  c.temp = axis.empty() || r.Column("temp_" + axis + "_C") < 0 ? r.Column("temp_C") : r.Column("temp_" + axis + "_C");
  c.station = r.Column("station");
  c.table_rate = r.Column("table_rate_deg_s");
  c.temp_chamber = r.Column("temp_chamber_C");
  return c;
}

void DataReader::Plan() {
  want_.numeric = {columns_.time, columns_.output};
  if (columns_.temp >= 0) {
    slot_temp_ = static_cast<int>(want_.numeric.size());
    want_.numeric.push_back(columns_.temp);
  }
  if (columns_.table_rate >= 0) {
    slot_table_ = static_cast<int>(want_.numeric.size());
    want_.numeric.push_back(columns_.table_rate);
  }
  if (columns_.temp_chamber >= 0) {
    slot_chamber_ = static_cast<int>(want_.numeric.size());
    want_.numeric.push_back(columns_.temp_chamber);
  }
  plain_.numeric = want_.numeric;  // time, output, then temp_C, table_rate_deg_s and temp_chamber_C where present
  static_assert(std::string_view(kNumberColumns[2]) == "temp_C" &&
                    std::string_view(kNumberColumns[3]) == "table_rate_deg_s" &&
                    std::string_view(kNumberColumns[4]) == "temp_chamber_C",
                "the optional number columns Plan adds, in its order");
  plain_.increasing = 0;
  plain_.same_text = columns_.station;
  want_.text = {columns_.output, columns_.time};
  if (columns_.station >= 0) {
    slot_station_ = static_cast<int>(want_.text.size());
    want_.text.push_back(columns_.station);
  }
  static_assert(std::string_view(kTextColumns[2]) == "station", "the optional text column Plan adds");
}

size_t DataReader::NextBatch(double* time_s, double* output, std::string_view station, size_t max) {
  if (!have_prev_) return 0;  // the first row by Next
  // The other numeric columns are read (and checked) as Next reads them,
  // into scratch.
  const size_t extra = plain_.numeric.size() - 2;
  if (scratch_.size() < extra * max) scratch_.resize(extra * max);
  double* out[kMaxNumbers] = {time_s, output};
  for (size_t k = 0; k < extra; ++k) out[2 + k] = scratch_.data() + k * max;
  return csv_.NextPlainRows(plain_, out, &prev_time_s_, station, max);
}

bool DataReader::Next(DataRow* row) {
  double num[kMaxNumbers];
  std::string_view txt[kMaxTexts];
  if (!csv_.NextColumns(want_, num, txt)) return false;
  row->time_s = num[0];
  if (have_prev_ && !(row->time_s > prev_time_s_))
    throw Error(csv_.path(), static_cast<int>(csv_.line()),
                "time_s " + std::string(txt[1]) + " is not after the previous row's " +
                    FormatDouble(prev_time_s_));
  RefuseTimeBeyondAnyClock(csv_.path(), csv_.line(), row->time_s, txt[1]);
  have_prev_ = true;
  prev_time_s_ = row->time_s;
  row->output = num[1];
  row->output_text = txt[0];
  row->output_offset = static_cast<size_t>(txt[0].data() - csv_.Line().data());  // both views of one line
  if (slot_temp_ >= 0) row->temp_C = num[slot_temp_];
  if (slot_table_ >= 0) row->table_rate_deg_s = num[slot_table_];
  if (slot_chamber_ >= 0) row->temp_chamber_C = num[slot_chamber_];
  row->station = slot_station_ >= 0 ? txt[slot_station_] : std::string_view();
  return true;
}

}  // namespace gyrocal
