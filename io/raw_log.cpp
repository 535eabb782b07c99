#include "io/raw_log.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "calib/error.h"
#include "io/number.h"

namespace gyrocal {

namespace {

// The canonical columns a log may map, and the factor to s for the times.
struct TimeUnit {
  const char* name;
  double to_s;
};
constexpr TimeUnit kTimeUnits[] = {{"time_s", 1.0}, {"time_ms", 1e-3}, {"time_us", 1e-6}, {"time_ns", 1e-9}};
constexpr const char* kOtherColumns[] = {"temp_C", "table_rate_deg_s", "table_angle_deg", "station"};

bool Known(const std::string& name) {
  for (const auto& t : kTimeUnits)
    if (name == t.name) return true;
  for (const auto& k : kOutputKinds)
    if (name == k.column) return true;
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

std::vector<std::string> Split(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  if (delimiter == ' ') {
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= line.size()) break;
      size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      out.push_back(line.substr(i, j - i));
      i = j;
    }
    return out;
  }
  size_t start = 0;
  for (;;) {
    const size_t at = line.find(delimiter, start);
    out.push_back(Trim(line.substr(start, at == std::string::npos ? std::string::npos : at - start)));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return out;
}

std::string DelimiterName(char d) { return d == '\t' ? "tab" : d == ' ' ? "space" : std::string(1, d); }

// Where each canonical column is in the header (-1: absent), and its sign.
struct Layout {
  int time = -1, output = -1, temp = -1, table_rate = -1, table_angle = -1, station = -1;
  double time_to_s = 1.0;
  double sign[6] = {1, 1, 1, 1, 1, 1};  // by the order above
  OutputKind kind = OutputKind::kRateDegS;
};

int Find(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

Layout LayoutOf(const std::vector<std::string>& header, const std::vector<ColumnMapping>& mapping,
                const std::string& path, char delimiter) {
  auto source_of = [&](const std::string& canonical, double* sign) -> int {
    for (const auto& m : mapping)
      if (m.canonical == canonical) {
        const int i = Find(header, m.source);
        if (i < 0) {
          std::string found;
          for (const auto& h : header) found += (found.empty() ? "'" : ", '") + h + "'";
          throw Error(path, 1,
                      "no column '" + m.source + "' (mapped to " + canonical + ") in the header; found " + found +
                          " with delimiter '" + DelimiterName(delimiter) + "'");
        }
        *sign = m.negate ? -1.0 : 1.0;
        return i;
      }
    return Find(header, canonical);
  };
  Layout l;
  for (const auto& t : kTimeUnits) {
    const int i = source_of(t.name, &l.sign[0]);
    if (i >= 0) {
      l.time = i;
      l.time_to_s = t.to_s;
      break;
    }
  }
  for (const auto& k : kOutputKinds) {
    const int i = source_of(k.column, &l.sign[1]);
    if (i >= 0) {
      l.output = i;
      l.kind = k.kind;
      break;
    }
  }
  l.temp = source_of("temp_C", &l.sign[2]);
  l.table_rate = source_of("table_rate_deg_s", &l.sign[3]);
  l.table_angle = source_of("table_angle_deg", &l.sign[4]);
  l.station = source_of("station", &l.sign[5]);
  if (l.time < 0 || l.output < 0) {
    std::string found;
    for (const auto& h : header) found += (found.empty() ? "'" : ", '") + h + "'";
    throw Error(path, 1,
                std::string(l.time < 0 ? "no time column (time_s, time_ms, time_us or time_ns)"
                                       : "no output column (rate_deg_s, rate_deg_h, rate_rad_s, dtheta_deg or pulses)") +
                    " in the header; found " + found + " with delimiter '" + DelimiterName(delimiter) +
                    "': name the log's columns with --columns");
  }
  return l;
}

double Number(const std::vector<std::string>& f, int i, const std::string& path, int64_t line,
              const std::vector<std::string>& header) {
  double x;
  if (i >= static_cast<int>(f.size()))
    throw Error(path, static_cast<int>(line), "the row has no field for column '" + header[i] + "'");
  if (!ParseDouble(f[i], &x) || !std::isfinite(x))
    throw Error(path, static_cast<int>(line), "column '" + header[i] + "': '" + f[i] + "' is not a finite number");
  return x;
}

// The encoder angle (deg, may wrap at 360) as a rate: unwrapped sample to
// sample (a step turns the table less than half a turn), then the centred
// difference over about a second. One sample's step over its own interval
// would be biased by timestamp jitter (the mean of d/dt is not d/mean dt);
// over a second the jitter's share is a millionth.
void AnglesToRates(const std::vector<double>& angle_deg, RawLog* log) {
  const size_t n = log->samples.size();
  std::vector<double> unwrapped(n);
  unwrapped[0] = angle_deg[0];
  for (size_t k = 1; k < n; ++k) {
    double d = angle_deg[k] - angle_deg[k - 1];
    d -= 360.0 * std::round(d / 360.0);
    unwrapped[k] = unwrapped[k - 1] + d;
  }
  const double span_s = log->samples[n - 1].time_s - log->samples[0].time_s;
  const size_t half = n > 1 ? std::max<size_t>(1, static_cast<size_t>(0.5 * (n - 1) / std::max(span_s, 1e-9))) : 0;
  for (size_t k = 0; k < n; ++k) {
    const size_t a = k >= half ? k - half : 0, b = std::min(n - 1, k + half);
    log->samples[k].table_rate_deg_s =
        b > a ? (unwrapped[b] - unwrapped[a]) / (log->samples[b].time_s - log->samples[a].time_s) : 0.0;
  }
}

double MedianStep_s(const std::vector<RawSample>& samples) {
  std::vector<double> d;
  for (size_t i = 1; i < samples.size(); ++i) d.push_back(samples[i].time_s - samples[i - 1].time_s);
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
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
                  "dtheta_deg, pulses, temp_C, table_rate_deg_s, table_angle_deg, station)");
    out.push_back(m);
  }
  return out;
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

RawLog ReadRawLog(const std::string& path, const std::vector<ColumnMapping>& mapping, char delimiter) {
  std::ifstream in(path);
  if (!in) throw Error(path, 0, "cannot open file");
  RawLog log;
  log.path = path;
  std::string text;
  int64_t line = 0;
  std::vector<std::string> header;
  while (std::getline(in, text)) {
    ++line;
    const std::string t = Trim(text);
    if (t.empty() || t[0] == '#') continue;
    log.delimiter = delimiter ? delimiter : DetectDelimiter(text);
    header = Split(text, log.delimiter);
    break;
  }
  if (header.empty()) throw Error(path, 0, "no header line");
  const Layout l = LayoutOf(header, mapping, path, log.delimiter);
  log.output_kind = l.kind;
  log.has_temp = l.temp >= 0;
  log.has_table_rate = l.table_rate >= 0 || l.table_angle >= 0;
  log.has_station = l.station >= 0;
  std::vector<double> angles;
  while (std::getline(in, text)) {
    ++line;
    const std::string t = Trim(text);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> f = Split(text, log.delimiter);
    RawSample s;
    s.line = line;
    s.time_s = l.sign[0] * Number(f, l.time, path, line, header) * l.time_to_s;
    if (!log.samples.empty() && !(s.time_s > log.samples.back().time_s))
      throw Error(path, static_cast<int>(line), "time " + f[l.time] + " is not after the previous row's");
    s.output = l.sign[1] * Number(f, l.output, path, line, header);
    if (l.temp >= 0) s.temp_C = l.sign[2] * Number(f, l.temp, path, line, header);
    if (l.table_rate >= 0) s.table_rate_deg_s = l.sign[3] * Number(f, l.table_rate, path, line, header);
    if (l.table_angle >= 0 && l.table_rate < 0) angles.push_back(l.sign[4] * Number(f, l.table_angle, path, line, header));
    if (l.station >= 0) log.stations.push_back(l.station < static_cast<int>(f.size()) ? f[l.station] : "");
    log.samples.push_back(s);
  }
  if (log.samples.empty()) throw Error(path, 0, "no data rows");
  log.sample_interval_s = MedianStep_s(log.samples);
  if (!angles.empty()) AnglesToRates(angles, &log);
  return log;
}

}  // namespace gyrocal
