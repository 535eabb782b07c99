#include "io/raw_log.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <thread>

#include <fast_float/fast_float.h>

#include "calib/error.h"
#include "calib/samples.h"
#include "calib/imu.h"
#include "calib/units.h"
#include "io/decimal.h"
#include "io/csv.h"
#include "io/delimiter_index.h"
#include "io/number.h"

namespace gyrocal {

namespace {

// The canonical columns a log may map, and the factor to s for the times.
struct TimeUnit {
  const char* name;
  double per_s;  // divided by, not multiplied by 1e-3: 1001 ms reads as 1.001 s, not 1.0010000000000001
  int decimals;  // log10(per_s)
};
constexpr TimeUnit kTimeUnits[] = {
    {"time_s", 1.0, 0}, {"time_ms", 1e3, 3}, {"time_us", 1e6, 6}, {"time_ns", 1e9, 9}};
constexpr const char* kOtherColumns[] = {"temp_C", "table_rate_deg_s", "table_angle_deg", "station", "temp_chamber_C"};

// The columns that hold a temperature (degC): the gyro's and the chamber's.
bool IsTemperatureColumn(const std::string& canonical) {
  return canonical == "temp_C" || canonical == "temp_chamber_C";
}

bool Known(const std::string& name) {
  for (const auto& t : kTimeUnits)
    if (name == t.name) return true;
  for (const auto& k : kOutputKinds)
    if (name == k.column || (!k.increment && (name == AxisColumn(k.column, "x") || name == AxisColumn(k.column, "y") ||
                                              name == AxisColumn(k.column, "z"))))
      return true;  // a triad's rate_x_deg_s, ... (sensor: triad)
  for (const char* c : kOtherColumns)
    if (name == c) return true;
  return false;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\"");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\"");
  return s.substr(a, b - a + 1);
}


std::string DelimiterName(char d) { return d == '\t' ? "tab" : d == ' ' ? "space" : std::string(1, d); }

// Where each canonical column is in the header (-1: absent), and its sign.
struct Layout {
  int time = -1, output = -1, temp = -1, table_rate = -1, table_angle = -1, station = -1, chamber = -1;
  int output_y = -1, output_z = -1;  // a triad's gyros y and z (output: gyro x)
  double time_per_s = 1.0;
  int time_decimals = 0;
  double sign[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};  // by the order above
  double per_unit[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1}, zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // --scale, by the same order
  char decimal = '.';
  OutputKind kind = OutputKind::kRateDegS;
  // A field's value in canonical units.
  double Value(int k, double x) const { return sign[k] * (x - zero[k]) / per_unit[k]; }
};

int Find(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

bool Mapped(const std::vector<ColumnMapping>& mapping, const std::string& canonical) {
  return std::any_of(mapping.begin(), mapping.end(), [&](const ColumnMapping& m) { return m.canonical == canonical; });
}

// A column mapped into a triad's log that its import does not read: never
// dropped unsaid.
void RefuseColumnsATriadDoesNotRead(const std::vector<ColumnMapping>& mapping, const std::string& path,
                                    int header_line) {
  static const std::pair<const char*, const char*> kNotRead[] = {
      {"temp_chamber_C", "a triad's log cannot carry (the thermal lag is a single gyro's for now)"},
      {"table_rate_deg_s", "a triad's import does not read (its stations' rates are the plan's)"},
      {"table_angle_deg", "a triad's import does not read (its stations' rates are the plan's)"}};
  for (const auto& [column, why] : kNotRead)
    if (Mapped(mapping, column))
      throw Error(path, header_line, std::string("--columns maps ") + column + ", which " + why + ": leave it out");
}

// The time or rate column the layout lacks, with what the header holds.
Error MissingColumns(const Layout& l, LogGyros gyros, const std::string& found_text, const std::string& path,
                     int header_line) {
  return Error(path, header_line,
               std::string(l.time < 0 ? "no time column (time_s, time_ms, time_us or time_ns)"
                           : gyros == LogGyros::kTriad
                               ? "no triad rate columns (rate_x_deg_s, rate_y_deg_s, rate_z_deg_s, or in deg_h or rad_s)"
                               : "no output column (rate_deg_s, rate_deg_h, rate_rad_s, dtheta_deg or pulses)") +
                   found_text + ": name the log's columns with --columns" +
                   (l.time >= 0 && gyros == LogGyros::kTriad ? " (rate_x_deg_s=gx,...)" : ""));
}

Layout LayoutOf(const std::vector<std::string>& header, const std::vector<ColumnMapping>& mapping,
                const std::string& path, char delimiter, int header_line, LogGyros gyros) {
  Layout l;
  std::string found;
  for (const auto& h : header) found += (found.empty() ? "'" : ", '") + h + "'";
  const std::string found_text = " in the header; found " + found + " with delimiter '" + DelimiterName(delimiter) + "'";
  auto source_of = [&](const std::string& canonical, double* sign) -> int {
    const size_t k = static_cast<size_t>(sign - l.sign);
    for (const auto& m : mapping)
      if (m.canonical == canonical) {
        const int i = Find(header, m.source);
        if (i < 0)
          throw Error(path, header_line, "no column '" + m.source + "' (mapped to " + canonical + ")" + found_text);
        *sign = m.negate ? -1.0 : 1.0;
        l.per_unit[k] = m.per_unit;
        l.zero[k] = m.zero;
        return i;
      }
    return Find(header, canonical);
  };
  // A mapped time column first: --columns time_ms=time_s reads a column
  // named time_s as milliseconds.
  for (const bool mapped : {true, false})
    for (const auto& t : kTimeUnits) {
      if (l.time >= 0 || Mapped(mapping, t.name) != mapped) continue;
      const int i = source_of(t.name, &l.sign[0]);
      if (i >= 0) {
        l.time = i;
        l.time_per_s = t.per_s;
        l.time_decimals = t.decimals;
      }
    }
  for (const auto& k : kOutputKinds) {
    if (gyros == LogGyros::kTriad) {  // gyro x's column names the kind; y and z must be beside it
      if (k.increment) continue;
      const int i = source_of(AxisColumn(k.column, "x"), &l.sign[1]);
      if (i < 0) continue;
      l.output = i;
      l.kind = k.kind;
      int* const yz[2] = {&l.output_y, &l.output_z};
      for (int a = 0; a < 2; ++a) {
        const std::string name = AxisColumn(k.column, a == 0 ? "y" : "z");
        *yz[a] = source_of(name, &l.sign[7 + a]);
        if (*yz[a] < 0)
          throw Error(path, header_line,
                      "no '" + name + "' column beside '" + AxisColumn(k.column, "x") + "'" + found_text);
      }
      break;
    }
    const int i = source_of(k.column, &l.sign[1]);
    if (i >= 0) {
      l.output = i;
      l.kind = k.kind;
      break;
    }
  }
  l.temp = source_of("temp_C", &l.sign[2]);
  if (gyros == LogGyros::kOne) {
    l.table_rate = source_of("table_rate_deg_s", &l.sign[3]);
    l.table_angle = source_of("table_angle_deg", &l.sign[4]);
  }
  l.station = source_of("station", &l.sign[5]);
  if (gyros == LogGyros::kOne)
    l.chamber = source_of("temp_chamber_C", &l.sign[6]);
  else
    RefuseColumnsATriadDoesNotRead(mapping, path, header_line);
  if (l.time < 0 || l.output < 0) throw MissingColumns(l, gyros, found_text, path, header_line);
  return l;
}

}  // namespace

std::vector<ColumnMapping> ParseColumnMap(const std::string& text) {
  std::vector<ColumnMapping> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t at = text.find(',', start);
    const std::string item = Trim(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    start = at == std::string::npos ? text.size() + 1 : at + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw Error("--columns: '" + item + "' is not canonical=source");
    ColumnMapping m;
    m.canonical = Trim(item.substr(0, eq));
    m.source = Trim(item.substr(eq + 1));
    if (!m.source.empty() && m.source[0] == '-') {
      m.negate = true;
      m.source = Trim(m.source.substr(1));
    }
    if (!Known(m.canonical))
      throw Error("--columns: '" + m.canonical +
                  "' is not a gyrocal column (time_s, time_ms, time_us, time_ns, rate_deg_s, rate_deg_h, rate_rad_s, "
                  "dtheta_deg, pulses, temp_C, temp_chamber_C, table_rate_deg_s, table_angle_deg, station; a "
                  "triad's rate_x_deg_s, rate_y_deg_s, rate_z_deg_s, or in deg_h or rad_s)");
    out.push_back(m);
  }
  return out;
}

namespace {

// A quantity's unit in a pivot unit (deg/h for rates, degC for temperature
// steps): 0 for a unit gyrocal does not know.
double RateUnit_deg_h(const std::string& unit) {
  if (unit == "dps") return *DegHPerGyroUnit(GyroUnit::kDegS);
  for (const GyroUnit u : kGyroUnits)
    if (unit == GyroUnitText(u)) return DegHPerGyroUnit(u).value_or(0.0);
  return 0.0;
}
double CanonicalRateUnit_deg_h(const std::string& column) {
  const auto kind = OutputKindFromColumn(BaseOutputColumn(column));
  if (!kind || InfoOf(*kind).increment) return 0.0;
  return OutputToRate_deg_h(*kind, 1.0, /*dt_s=*/1.0, /*S0_arcsec_per_pulse=*/0.0);  // a rate's own unit
}

std::string Unparenthesised(std::string s) {
  s = Trim(s);
  if (s.size() >= 2 && s.front() == '(' && s.back() == ')') s = Trim(s.substr(1, s.size() - 2));
  return s;
}

// The columns a --scale KEY names in the mapping: rate (the output column,
// or a triad's three), temp, or one canonical name.
std::vector<ColumnMapping*> ScaledColumns(const std::string& key, const std::string& text,
                                          std::vector<ColumnMapping>* mapping) {
  std::vector<ColumnMapping*> out;
  for (ColumnMapping& m : *mapping) {
    const bool output = OutputKindFromColumn(BaseOutputColumn(m.canonical)).has_value();
    if ((key == "rate" && output) || (key == "temp" && m.canonical == "temp_C") || key == m.canonical) {
      if (!output && !IsTemperatureColumn(m.canonical))
        throw Error("--scale '" + text + "': " + m.canonical +
                    " is neither a rate nor a temperature (temp_C, temp_chamber_C): only those take a scale");
      if (output && CanonicalRateUnit_deg_h(m.canonical) == 0.0)
        throw Error("--scale '" + text + "': " + m.canonical + " is an increment; scale a rate column");
      out.push_back(&m);
    }
  }
  if (out.empty())
    throw Error("--scale '" + text + "': no " + (key == "temp" ? "temp_C" : "rate") +
                " column is mapped in --columns (e.g. rate_deg_s=Kreisel [mV])");
  return out;
}

void ApplyScale(const std::string& text, std::vector<ColumnMapping>* mapping) {
  const std::string bad = "--scale '" + text + "': ";
  const size_t eq = text.find('='), colon = text.find(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq)
    throw Error(bad + "not KEY=K:UNIT[:ZERO] (e.g. rate=10:mV/(deg/s), or rate=6258:counts/(rad/s):32768)");
  const std::vector<ColumnMapping*> columns = ScaledColumns(Trim(text.substr(0, eq)), text, mapping);
  std::string unit = text.substr(colon + 1), zero_text;
  const size_t last = unit.rfind(':');
  if (last != std::string::npos) {
    zero_text = unit.substr(last + 1);
    unit = unit.substr(0, last);
  }
  double k = 0, zero = 0;
  if (!ParseDouble(text.substr(eq + 1, colon - eq - 1), &k) || !std::isfinite(k) || k == 0)
    throw Error(bad + "the scale factor is not a finite, non-zero number");
  if (!zero_text.empty() && (!ParseDouble(zero_text, &zero) || !std::isfinite(zero)))
    throw Error(bad + "the zero '" + zero_text + "' is not a finite number");
  const size_t slash = unit.find('/');
  const std::string source_unit = Trim(unit.substr(0, slash)),
                    per = slash == std::string::npos ? "" : Unparenthesised(unit.substr(slash + 1));
  for (ColumnMapping* m : columns) {
    const bool temp = IsTemperatureColumn(m->canonical);
    const double per_in_pivot = temp ? (per == "degC" || per == "C" || per == "K" ? 1.0 : 0.0) : RateUnit_deg_h(per);
    if (source_unit.empty() || per_in_pivot == 0.0)
      throw Error(bad + "the unit '" + unit + "' is not SOURCE/" +
                  (temp ? "degC (e.g. mV/degC)" : "(deg/s), (deg/h) or (rad/s) (e.g. mV/(deg/s))"));
    m->per_unit = k * (temp ? 1.0 : CanonicalRateUnit_deg_h(m->canonical)) / per_in_pivot;
    m->zero = zero;
    m->scale_text = Trim(text);
    m->scale_value = k;
    m->scale_unit = source_unit + "/" + (per.find('/') != std::string::npos ? "(" + per + ")" : per);
  }
}

}  // namespace

void ApplyScales(const std::vector<std::string>& texts, std::vector<ColumnMapping>* mapping) {
  for (const std::string& t : texts) ApplyScale(t, mapping);
}

bool HasScale(const std::vector<ColumnMapping>& mapping) {
  return std::any_of(mapping.begin(), mapping.end(), [](const ColumnMapping& m) { return !m.scale_text.empty(); });
}

LogSyntax ParseLogSyntax(const std::string& delimiter, const std::string& decimal, int skip_lines) {
  LogSyntax syntax;
  if (delimiter == "," || delimiter == ";") syntax.delimiter = delimiter[0];
  else if (delimiter == "tab") syntax.delimiter = '\t';
  else if (delimiter == "space") syntax.delimiter = ' ';
  else if (delimiter != "auto") throw Error("--delimiter: '" + delimiter + "' is not auto, ',', ';', tab or space");
  if (decimal != "." && decimal != ",") throw Error("--decimal: '" + decimal + "' is not '.' or ','");
  syntax.decimal = decimal[0];
  if (skip_lines < -1) throw Error("--skip-lines: " + std::to_string(skip_lines) + " is negative");
  syntax.skip_lines = skip_lines;
  return syntax;
}

char DetectDelimiter(const std::string& header_line) {
  const char candidates[] = {',', ';', '\t'};
  char best = ' ';
  long most = 0;
  for (char c : candidates) {
    const long n = std::count(header_line.begin(), header_line.end(), c);
    if (n > most) {
      most = n;
      best = c;
    }
  }
  return best;
}

namespace {

std::string_view Trimmed(const char* a, const char* b) {
  while (a < b && (*a == ' ' || *a == '\t' || *a == '"')) ++a;
  while (b > a && (b[-1] == ' ' || b[-1] == '\t' || b[-1] == '\r' || b[-1] == '"')) --b;
  return std::string_view(a, static_cast<size_t>(b - a));
}

// The fields of a data row, split in place up to field `need` (the rest of
// the row is not looked at) into out[0 .. need]; returns how many there
// are. Runs of blanks for the ' ' delimiter.
size_t SplitView(std::string_view line, char delimiter, size_t need, std::string_view* out) {
  const char* p = line.data();
  const char* const e = p + line.size();
  size_t n = 0;
  if (delimiter == ' ') {
    while (p < e && n <= need) {
      while (p < e && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (p >= e) break;
      const char* q = p;
      while (q < e && *q != ' ' && *q != '\t' && *q != '\r') ++q;
      out[n++] = std::string_view(p, static_cast<size_t>(q - p));
      p = q;
    }
    return n;
  }
  while (n <= need) {
    const char* q = p;
    while (q < e && *q != delimiter) ++q;
    out[n++] = Trimmed(p, q);
    if (q == e) break;
    p = q + 1;
  }
  return n;
}

// A whole field as a number (a leading '+' allowed, as ParseDouble does),
// with the log's decimal mark.
bool FieldNumber(std::string_view f, double* x, char decimal = '.') {
  const char* a = f.data();
  const char* const b = a + f.size();
  if (a < b && *a == '+') ++a;
  if (a == b) return false;
  const auto r = fast_float::from_chars_advanced(a, b, *x, fast_float::parse_options{fast_float::chars_format::general, decimal});
  return r.ec == std::errc() && r.ptr == b;
}

// A line's fields under delimiter d (blanks and quotes trimmed).
std::vector<std::string_view> FieldsOf(std::string_view line, char d) {
  std::vector<std::string_view> out(line.size() + 1);
  out.resize(SplitView(line, d, line.size(), out.data()));
  return out;
}

// Whether `names` is a header over `row`: as many fields (two or more), a
// name that is not a number, and a row mostly of numbers.
bool HeadsRow(std::string_view names, std::string_view row, const LogSyntax& syntax) {
  const char d = syntax.delimiter ? syntax.delimiter : DetectDelimiter(std::string(names));
  const auto head = FieldsOf(names, d), values = FieldsOf(row, d);
  if (head.size() < 2 || head.size() != values.size()) return false;
  double x;
  size_t numbers = 0;
  for (std::string_view v : values) numbers += FieldNumber(v, &x, syntax.decimal) ? 1 : 0;
  const bool named = std::any_of(head.begin(), head.end(), [&](std::string_view h) { return !FieldNumber(h, &x, syntax.decimal); });
  return named && 2 * numbers >= values.size();
}

bool IsTextLine(const std::string& line) {
  const size_t a = line.find_first_not_of(" \t\r");
  return a != std::string::npos && line[a] != '#';
}

// A field as a finite number: a plain decimal by the fast path (the buffer
// readable around it as decimal.h asks), anything else as FieldNumber reads it.
bool FiniteField(std::string_view f, double* x) {
  return ParsePlainDecimal(f.data(), f.data() + f.size(), x) || (FieldNumber(f, x) && std::isfinite(*x));
}

constexpr size_t kPrefillRows = 4096;  // rows read ahead for the sample interval

}  // namespace

char* WriteField(const FieldText& f, char* out) {
  std::string_view t = f.text;
  if (f.negate) {
    if (!t.empty() && t.front() == '-') {
      t.remove_prefix(1);
    } else {
      if (!t.empty() && t.front() == '+') t.remove_prefix(1);
      *out++ = '-';
    }
  }
  return CopyShortText(t.data(), t.size(), out);
}

std::string DecimalCommaHint(std::string_view field, char decimal) {
  return decimal == '.' && field.find(',') != std::string_view::npos ? " (a decimal comma? give --decimal ,)" : "";
}

std::string BaseOutputColumn(const std::string& column) {
  for (const auto& k : kOutputKinds)
    for (const char* axis : {"x", "y", "z"})
      if (AxisColumn(k.column, axis) == column) return k.column;
  return column;
}

int64_t HeaderLine(const std::string& path, const LogSyntax& syntax) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(path, 0, "cannot open file");
  std::vector<std::pair<int64_t, std::string>> lines;  // text lines, numbered
  std::string line;
  int64_t n = 0;
  constexpr size_t kLooked = 200;
  for (int c; lines.size() < kLooked && (c = std::fgetc(file)) != EOF;) {
    if (c != '\n') {
      line += static_cast<char>(c);
      continue;
    }
    if (++n > syntax.skip_lines && IsTextLine(line)) lines.emplace_back(n, line);
    line.clear();
  }
  if (!line.empty() && ++n > syntax.skip_lines && IsTextLine(line) && lines.size() < kLooked) lines.emplace_back(n, line);
  std::fclose(file);
  if (lines.empty()) throw Error(path, 0, syntax.skip_lines > 0 ? "no header line after the lines skipped" : "no header line");
  if (syntax.skip_lines >= 0) return lines.front().first;
  for (size_t i = 0; i + 1 < lines.size(); ++i)
    if (HeadsRow(lines[i].second, lines[i + 1].second, syntax)) return lines[i].first;
  // Rows of decimal commas read without --decimal: the header above them,
  // so that the first row's error names the comma.
  LogSyntax comma = syntax;
  comma.decimal = ',';
  for (size_t i = 0; syntax.decimal == '.' && i + 1 < lines.size(); ++i)
    if (HeadsRow(lines[i].second, lines[i + 1].second, comma)) return lines[i].first;
  return lines.front().first;  // none looks like one: the first, whose error then says why
}

// A row read ahead: the first rows (for the sample interval), and with an
// encoder angle the second of rows after it that its rate needs.
struct Pending {
  RawSample s;
  double unwrapped_deg = 0;
  std::string line;
};

struct RawLogReader::Impl {
  std::FILE* file = nullptr;
  // The file's bytes [pos, end) of data(), which starts kFront bytes into
  // buf and holds cap bytes: the number parser may read a little before a
  // field and past the end of a line.
  static constexpr size_t kFront = kDecimalReadBehind;
  static constexpr size_t kBack = 64;  // FastNext's look at a row
  static_assert(kBack >= kDecimalReadAhead, "room past the data for the number parser");
  std::vector<char> buf;
  size_t cap = 0;
  char* data() { return buf.data() + kFront; }
  void Reserve(size_t usable) {
    std::vector<char> grown(kFront + usable + kBack);
    if (end > 0) std::memcpy(grown.data() + kFront, data(), end);
    buf.swap(grown);
    cap = usable;
  }
  size_t pos = 0, end = 0;
  int64_t base = 0;    // the file offset of data()[0]
  int64_t limit = -1;  // no line from this offset on (-1: to the end)
  int64_t line_offset = 0;  // of the line NextLine returned last
  bool file_done = false;
  bool unterminated = false;  // the line NextLine returned last ended the file without its '\n'
  int64_t line = 0, bytes = 0;
  std::vector<std::string> header;
  int64_t header_line = 1;
  Layout layout;
  bool angle = false;  // the table rate comes from the encoder angle
  size_t need = 0;     // the highest column index a row must have
  std::vector<std::string_view> fields;  // need + 1 of them
  size_t field_count = 0;                // of which the row has
  // Rows read ahead: absolute row numbers [next - half, read) are in the
  // ring, row i at ring[i % ring.size()]. Past the first rows of a log
  // without an angle, rows go straight from the buffer (next == read).
  std::vector<Pending> ring = std::vector<Pending>(kPrefillRows + 1);
  int64_t read = 0, next = 0, half = 0;
  bool rows_done = false;
  double last_time_s = 0, last_angle_deg = 0, last_unwrapped_deg = 0;
  ~Impl() {
    if (file) std::fclose(file);
  }
  Pending& At(int64_t i) { return ring[static_cast<size_t>(i) % ring.size()]; }
  Impl() { Reserve(size_t{1} << 20); }
  bool NextLine(std::string_view* out);
  bool NextDataLine(std::string_view* out);
  void Texts(RawTexts* t) const;
};

// The next line of the file, without its '\n'; false at the end.
bool RawLogReader::Impl::NextLine(std::string_view* out) {
  for (;;) {
    if (limit >= 0 && base + static_cast<int64_t>(pos) >= limit) return false;
    const char* nl = static_cast<const char*>(std::memchr(data() + pos, '\n', end - pos));
    if (nl || (file_done && pos < end)) {
      const size_t len = nl ? static_cast<size_t>(nl - (data() + pos)) : end - pos;
      *out = std::string_view(data() + pos, len);
      line_offset = base + static_cast<int64_t>(pos);
      unterminated = nl == nullptr;
      pos += len + (nl ? 1 : 0);
      bytes += static_cast<int64_t>(len) + 1;
      ++line;
      return true;
    }
    if (file_done) return false;
    std::memmove(data(), data() + pos, end - pos);
    base += static_cast<int64_t>(pos);
    end -= pos;
    pos = 0;
    if (end == cap) Reserve(2 * cap);  // a line longer than the buffer
    size_t want = cap - end;  // not past the limit: a piece's reader reads its piece only
    if (limit >= 0) want = std::min(want, static_cast<size_t>(std::max<int64_t>(0, limit - base - static_cast<int64_t>(end))));
    const size_t got = want > 0 ? std::fread(data() + end, 1, want, file) : 0;
    end += got;
    file_done = got < want || want == 0;  // the end of the file (or of the range), or an error
  }
}

// The next line that is neither blank nor a '#' comment.
bool RawLogReader::Impl::NextDataLine(std::string_view* out) {
  for (;;) {
    if (!NextLine(out)) return false;
    size_t a = 0;
    while (a < out->size() && ((*out)[a] == ' ' || (*out)[a] == '\t' || (*out)[a] == '\r')) ++a;
    if (a < out->size() && (*out)[a] != '#') return true;
  }
}

// The split fields as texts, with the mapping's signs.
void RawLogReader::Impl::Texts(RawTexts* t) const {
  const Layout& l = layout;
  const auto field = [&](int i, int sign_index) {
    FieldText f;
    if (i >= 0 && i < static_cast<int>(field_count)) f.text = fields[i];
    f.negate = l.sign[sign_index] < 0;
    return f;
  };
  t->time = field(l.time, 0);
  t->output = field(l.output, 1);
  t->temp_C = field(l.temp, 2);
  t->table_rate_deg_s = field(l.table_rate, 3);
  t->station = field(l.station, 5).text;
  t->temp_chamber_C = field(l.chamber, 6);
}

OutputKind RawLogReader::output_kind() const { return impl_->layout.kind; }
bool RawLogReader::has_temp() const { return impl_->layout.temp >= 0; }
bool RawLogReader::has_chamber_temp() const { return impl_->layout.chamber >= 0; }
bool RawLogReader::has_table_rate() const { return impl_->layout.table_rate >= 0 || impl_->layout.table_angle >= 0; }
bool RawLogReader::has_station() const { return impl_->layout.station >= 0; }
bool RawLogReader::has_encoder_angle() const { return impl_->angle; }
double RawLogReader::time_per_s() const { return impl_->layout.time_per_s; }
const std::string& RawLogReader::time_source() const { return impl_->header[impl_->layout.time]; }
const std::string& RawLogReader::output_source(int gyro) const {
  const Layout& l = impl_->layout;
  return impl_->header[gyro == 1 ? l.output_y : gyro == 2 ? l.output_z : l.output];
}
int RawLogReader::time_decimals() const { return impl_->layout.time_decimals; }

RawLogReader::RawLogReader(std::string path, const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax,
                           RawRead read, LogGyros gyros)
    : path_(std::move(path)), read_(read), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.header_line = HeaderLine(path_, syntax);
  m.file = std::fopen(path_.c_str(), "rb");
  if (!m.file) throw Error(path_, 0, "cannot open file");
  std::string_view text;
  while (m.line < m.header_line && m.NextLine(&text)) {
  }
  if (m.header_line == 1) DropByteOrderMark(&text);
  delimiter_ = syntax.delimiter ? syntax.delimiter : DetectDelimiter(std::string(text));
  if (syntax.decimal == delimiter_)
    throw Error(path_, static_cast<int>(m.header_line),
                std::string("the decimal mark '") + syntax.decimal + "' is also the field delimiter: give --delimiter");
  m.header = std::vector<std::string>();
  for (std::string_view name : FieldsOf(text, delimiter_)) m.header.emplace_back(name);
  m.layout = LayoutOf(m.header, mapping, path_, delimiter_, static_cast<int>(m.header_line), gyros);
  m.layout.decimal = syntax.decimal;
  const Layout& l = m.layout;
  m.angle = l.table_angle >= 0 && l.table_rate < 0;
  m.need = static_cast<size_t>(
      std::max({l.time, l.output, l.output_y, l.output_z, l.temp, l.table_rate, l.table_angle, l.station, l.chamber}));
  m.fields.resize(m.need + 1);
  Prefill();
}

RawLogReader::RawLogReader(const RawLogReader& whole, int64_t offset)
    : path_(whole.path_),
      read_(whole.read_),
      delimiter_(whole.delimiter_),
      interval_s_(whole.interval_s_),
      bytes_per_row_(whole.bytes_per_row_),
      impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const Impl& w = *whole.impl_;
  m.file = std::fopen(path_.c_str(), "rb");
  if (!m.file || std::fseek(m.file, static_cast<long>(offset), SEEK_SET) != 0) throw Error(path_, 0, "cannot open file");
  m.base = offset;
  m.header = w.header;
  m.header_line = w.header_line;
  m.layout = w.layout;
  m.need = w.need;
  m.fields.resize(m.need + 1);
}

RawLogReader::~RawLogReader() = default;

void RawLogReader::StopAt(int64_t offset) { impl_->limit = offset; }

void RawLogReader::Restart(int64_t begin, int64_t end) {
  Impl& m = *impl_;
  if (std::fseek(m.file, static_cast<long>(begin), SEEK_SET) != 0) throw Error(path_, 0, "cannot seek in the file");
  m.base = begin;
  m.pos = m.end = 0;
  m.file_done = m.rows_done = false;
  m.line = m.read = m.next = 0;
  m.limit = end;
}
int64_t RawLogReader::lines() const { return impl_->line; }
int64_t RawLogReader::header_line() const { return impl_->header_line; }
int64_t RawLogReader::next_offset() const { return impl_->base + static_cast<int64_t>(impl_->pos); }

// Reads the first rows, for the sample interval; sizes the ring for the
// encoder rate's window of about a second.
void RawLogReader::Prefill() {
  Impl& m = *impl_;
  const int64_t bytes_before = m.bytes;
  while (m.read < static_cast<int64_t>(kPrefillRows) && ReadRow()) {
  }
  if (m.read == 0) throw Error(path_, 0, "no data rows");
  if (read_ == RawRead::kTexts && !m.angle) return;  // no times parsed, and no window to size
  std::vector<double> steps;
  for (int64_t i = 1; i < m.read; ++i) steps.push_back(m.At(i).s.time_s - m.At(i - 1).s.time_s);
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    interval_s_ = steps[steps.size() / 2];
  }
  bytes_per_row_ = static_cast<double>(m.bytes - bytes_before) / static_cast<double>(m.read);
  if (!m.angle) return;
  m.half = std::max<int64_t>(1, std::llround(0.5 / interval_s_));
  const size_t cap = static_cast<size_t>(std::max<int64_t>(m.read, 2 * m.half + 1)) + 1;
  if (cap <= m.ring.size()) return;
  std::vector<Pending> grown(cap);
  for (int64_t i = 0; i < m.read; ++i) grown[static_cast<size_t>(i) % cap] = std::move(m.At(i));
  m.ring = std::move(grown);
}

// Splits a data line into fields and parses what the mode asks for: every
// value, or (kTexts) the time and angle of a log with an encoder angle.
void RawLogReader::Parse(std::string_view text, RawSample* s, double* unwrapped_deg) {
  Impl& m = *impl_;
  const Layout& l = m.layout;
  m.field_count = SplitView(text, delimiter_, m.need, m.fields.data());
  auto number = [&](int i) {
    double x;
    if (i >= static_cast<int>(m.field_count))
      throw Error(path_, static_cast<int>(m.line), "the row has no field for column '" + m.header[i] + "'");
    if (!FieldNumber(m.fields[i], &x, l.decimal) || !std::isfinite(x)) {
      throw Error(path_, static_cast<int>(m.line),
                  "column '" + m.header[i] + "': " + QuotedField(m.fields[i]) + " is not a finite number" +
                      DecimalCommaHint(m.fields[i], l.decimal));
    }
    return x;
  };
  s->line = m.line;
  s->offset = m.line_offset;
  if (read_ == RawRead::kValues || m.angle) {
    s->time_s = l.sign[0] * number(l.time) / l.time_per_s;
    RefuseTimeBeyondAnyClock(path_, m.line, s->time_s, m.fields[l.time]);
    if (m.read > 0 && !(s->time_s > m.last_time_s))
      throw Error(path_, static_cast<int>(m.line), "time " + std::string(m.fields[l.time]) + " is not after the previous row's");
    m.last_time_s = s->time_s;
  }
  if (read_ == RawRead::kValues) {
    s->output = l.Value(1, number(l.output));
    if (l.output_y >= 0) {  // a triad's
      s->output_y = l.Value(7, number(l.output_y));
      s->output_z = l.Value(8, number(l.output_z));
    }
    s->temp_C = l.temp >= 0 ? l.Value(2, number(l.temp)) : 0.0;
    s->table_rate_deg_s = l.table_rate >= 0 ? l.Value(3, number(l.table_rate)) : 0.0;
    s->temp_chamber_C = l.chamber >= 0 ? l.Value(6, number(l.chamber)) : 0.0;
  }
  if (m.angle) {
    // Unwrapped sample to sample: a step turns the table less than half a turn.
    const double angle = l.sign[4] * number(l.table_angle);
    double d = m.read > 0 ? angle - m.last_angle_deg : 0.0;
    d -= 360.0 * std::round(d / 360.0);
    m.last_unwrapped_deg = m.read > 0 ? m.last_unwrapped_deg + d : angle;
    m.last_angle_deg = angle;
    *unwrapped_deg = m.last_unwrapped_deg;
  }
}

// The row at pos when it is plain: the header's field count, each wanted
// number finite, the time after the row before's. Its field ends come from
// 64-byte vector compares at the row (no separate index pass: the row is
// in cache once). Blanks, quotes and a '\r' around a field are trimmed. On
// any doubt it returns false with nothing consumed, and Next's general
// path reads the row (and names its error). Not for the ' ' delimiter
// (runs of blanks) or a log with an encoder angle.
bool RawLogReader::FastNext(RawSample* s) {
  Impl& m = *impl_;
  const char* base = m.data();
  const size_t pos = m.pos;
  if (delimiter_ == ' ' || m.layout.decimal != '.' || pos >= m.end ||
      (m.limit >= 0 && m.base + static_cast<int64_t>(pos) >= m.limit))
    return false;
  const char lead = base[pos];
  if (lead == '#' || lead == '\n' || lead == '\r' || lead == ' ' || lead == '\t') return false;
  // The field ends, 64 bytes a look (the buffer is readable that far past
  // its data; bits past the data are masked off).
  const size_t n = m.header.size();
  size_t f = 0, start = pos;
  for (size_t at = pos; f < n; at += 64) {
    if (at >= m.end) return false;  // the buffer holds no whole row
    uint64_t mask = DelimiterMask64(base + at, delimiter_);
    if (m.end - at < 64) mask &= (uint64_t{1} << (m.end - at)) - 1;
    for (; mask && f < n; mask &= mask - 1, ++f) {
      const size_t end = at + static_cast<size_t>(__builtin_ctzll(mask));
      if (base[end] != (f + 1 < n ? delimiter_ : '\n')) return false;
      if (f <= m.need) m.fields[f] = Trimmed(base + start, base + end);
      start = end + 1;
    }
  }
  const Layout& l = m.layout;
  if (read_ == RawRead::kValues) {
    double v[7] = {0, 0, 0, 0, 0, 0, 0};
    const int column[7] = {l.time, l.output, l.temp, l.table_rate, l.chamber, l.output_y, l.output_z};
    for (int k = 0; k < 7; ++k)
      if (column[k] >= 0 && !FiniteField(m.fields[column[k]], &v[k])) return false;
    const double time_s = l.sign[0] * v[0] / l.time_per_s;
    if (m.read > 0 && !(time_s > m.last_time_s)) return false;
    m.last_time_s = s->time_s = time_s;
    s->output = l.Value(1, v[1]);
    s->temp_C = l.Value(2, v[2]);
    s->table_rate_deg_s = l.Value(3, v[3]);
    s->temp_chamber_C = l.Value(6, v[4]);
    s->output_y = l.Value(7, v[5]);
    s->output_z = l.Value(8, v[6]);
  }
  m.field_count = m.need + 1;
  m.line_offset = m.base + static_cast<int64_t>(pos);
  m.bytes += static_cast<int64_t>(start - pos);
  s->line = ++m.line;
  s->offset = m.line_offset;
  m.pos = start;
  return true;
}

// The next data row's text; false at the end. A row that ends the file
// without its line end is refused (ThrowRowWithoutLineEnd).
bool RawLogReader::NextRowText(std::string_view* text) {
  Impl& m = *impl_;
  if (!m.NextDataLine(text)) return false;
  if (m.unterminated) ThrowRowWithoutLineEnd(path_, m.line);
  return true;
}

// Reads the next data row into the ring; false at the end of the file.
bool RawLogReader::ReadRow() {
  Impl& m = *impl_;
  std::string_view text;
  if (!NextRowText(&text)) return false;
  Pending& p = m.At(m.read);
  p.line.assign(text.data(), text.size());
  Parse(p.line, &p.s, &p.unwrapped_deg);
  ++m.read;
  return true;
}

// The encoder angle's rate is the centred difference over about a second:
// one sample's step over its own interval would be biased by timestamp
// jitter (the mean of d/dt is not d/mean dt); over a second the jitter's
// share is a millionth.
bool RawLogReader::Next(RawSample* sample, RawTexts* texts) {
  Impl& m = *impl_;
  if (m.half == 0 && m.next == m.read) {  // straight from the buffer
    if (FastNext(sample)) {
      ++m.read;
      ++m.next;
      if (texts) m.Texts(texts);
      return true;
    }
    std::string_view text;
    if (m.rows_done || !NextRowText(&text)) {
      m.rows_done = true;
      return false;
    }
    double unused;
    Parse(text, sample, &unused);
    ++m.read;
    ++m.next;
    if (texts) m.Texts(texts);
    return true;
  }
  while (!m.rows_done && m.read <= m.next + m.half)
    if (!ReadRow()) m.rows_done = true;
  if (m.next >= m.read) return false;
  Pending& p = m.At(m.next);
  if (m.half > 0) {
    const int64_t a = std::max<int64_t>(0, m.next - m.half), b = std::min(m.read - 1, m.next + m.half);
    const Pending &pa = m.At(a), &pb = m.At(b);
    p.s.table_rate_deg_s = b > a ? (pb.unwrapped_deg - pa.unwrapped_deg) / (pb.s.time_s - pa.s.time_s) : 0.0;
  }
  *sample = p.s;
  if (texts) {
    m.field_count = SplitView(p.line, delimiter_, m.need, m.fields.data());
    m.Texts(texts);
  }
  ++m.next;
  return true;
}

namespace {

RawLog EmptyLogOf(const RawLogReader& reader) {
  RawLog log;
  log.path = reader.path();
  log.delimiter = reader.delimiter();
  log.header_line = reader.header_line();
  log.output_kind = reader.output_kind();
  log.has_temp = reader.has_temp();
  log.has_chamber_temp = reader.has_chamber_temp();
  log.has_table_rate = reader.has_table_rate();
  log.has_station = reader.has_station();
  log.has_encoder_angle = reader.has_encoder_angle();
  log.sample_interval_s = reader.sample_interval_s();
  return log;
}

// The reader's rows summed into blocks of per_block rows (a new block at
// each change of station name).
void ScanRows(RawLogReader& reader, int64_t per_block, RawLog* log) {
  const double dt = log->sample_interval_s;
  RawSample s;
  RawTexts texts;
  const std::string_view& name = texts.station;
  std::string current;
  double previous_t = 0;
  while (reader.Next(&s, log->has_station ? &texts : nullptr)) {
    const int64_t missing = log->rows > 0 ? MissingInStep(s.time_s - previous_t, dt) : 0;
    const bool renamed = log->has_station && (log->blocks.empty() || name != current);
    if (log->blocks.empty() || log->blocks.back().samples >= per_block || renamed) {
      LogBlock b;
      b.first_row = log->rows;
      b.t_first_s = s.time_s;
      b.first_line = s.line;
      b.first_offset = s.offset;
      b.missing_before = missing;
      if (log->has_station) {
        auto it = std::find(log->station_names.begin(), log->station_names.end(), name);
        b.station_name = static_cast<int>(it - log->station_names.begin());
        if (it == log->station_names.end()) log->station_names.emplace_back(name);
        current.assign(name.data(), name.size());
      }
      log->blocks.push_back(b);
    } else {
      log->blocks.back().missing_inside += missing;
    }
    LogBlock& b = log->blocks.back();
    b.t_last_s = s.time_s;
    ++b.samples;
    b.sum_output += s.output;
    b.sum_table_rate_deg_s += s.table_rate_deg_s;
    b.sum_temp_C += s.temp_C;
    previous_t = s.time_s;
    ++log->rows;
  }
}

// The tail's blocks after the head's: rows, lines and station names
// renumbered, the step across the seam checked and counted.
void AppendTail(RawLog tail, int64_t head_lines, RawLog* log) {
  if (tail.blocks.empty()) return;
  LogBlock& first = tail.blocks.front();
  const LogBlock& last = log->blocks.back();
  if (!(first.t_first_s > last.t_last_s))
    throw Error(log->path, static_cast<int>(first.first_line + head_lines),
                "time " + MessageNumber(first.t_first_s) + " s is not after the previous row's");
  first.missing_before = MissingInStep(first.t_first_s - last.t_last_s, log->sample_interval_s);
  for (LogBlock& b : tail.blocks) {
    b.first_row += log->rows;
    b.first_line += head_lines;
    if (b.station_name < 0) continue;
    const std::string& name = tail.station_names[b.station_name];
    auto it = std::find(log->station_names.begin(), log->station_names.end(), name);
    b.station_name = static_cast<int>(it - log->station_names.begin());
    if (it == log->station_names.end()) log->station_names.push_back(name);
  }
  log->blocks.insert(log->blocks.end(), tail.blocks.begin(), tail.blocks.end());
  log->rows += tail.rows;
}

// Where a long log is cut in two for two threads: the first line start
// after its middle; -1 for a log too short to gain from it, or one with an
// encoder angle.
int64_t SplitOffset(const RawLogReader& reader, int64_t file_size, int64_t from_bytes) {
  if (reader.has_encoder_angle() || file_size < from_bytes) return -1;
  std::FILE* f = std::fopen(reader.path().c_str(), "rb");
  if (!f) return -1;
  int64_t at = file_size / 2;
  std::fseek(f, static_cast<long>(at), SEEK_SET);
  for (int c = std::fgetc(f); c != EOF && c != '\n'; c = std::fgetc(f)) ++at;
  std::fclose(f);
  at += 1;
  return at < file_size && at > reader.next_offset() ? at : -1;
}

}  // namespace

RawLog ScanRawLog(const std::string& path, const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax,
                  int64_t two_threads_from_bytes) {
  RawLogReader reader(path, mapping, syntax);
  RawLog log = EmptyLogOf(reader);
  std::error_code ec;
  const int64_t file_size = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  log.bytes = file_size;
  const double est_rows = static_cast<double>(file_size) / reader.bytes_per_row();
  const int64_t per_block =
      std::max<int64_t>({1, std::llround(0.05 / log.sample_interval_s), static_cast<int64_t>(est_rows / 2e5) + 1});
  const int64_t split = SplitOffset(reader, file_size, two_threads_from_bytes);
  if (split < 0) {
    ScanRows(reader, per_block, &log);
    return log;
  }
  // Two halves at once; an error in the second counts for its line only
  // when the first has none before it.
  RawLogReader second(reader, split);
  reader.StopAt(split);
  RawLog tail = EmptyLogOf(reader);
  std::exception_ptr tail_error;
  std::thread t([&] {
    try {
      ScanRows(second, per_block, &tail);
    } catch (...) {
      tail_error = std::current_exception();
    }
  });
  std::exception_ptr head_error;
  try {
    ScanRows(reader, per_block, &log);
  } catch (...) {
    head_error = std::current_exception();
  }
  t.join();
  if (head_error) std::rethrow_exception(head_error);
  if (tail_error) {
    try {
      std::rethrow_exception(tail_error);
    } catch (const Error& e) {
      throw Error(e.file(), e.line() > 0 ? e.line() + static_cast<int>(reader.lines()) : 0, e.problem());
    }
  }
  AppendTail(std::move(tail), reader.lines(), &log);
  return log;
}

}  // namespace gyrocal
