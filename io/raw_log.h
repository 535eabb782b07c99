// raw_log.h: a lab's own log (a rate-table controller's or a DAQ's), read
// as it is: its delimiter, header names, time unit and sign conventions,
// mapped once to gyrocal's canonical columns (docs/formats.md, "Importing").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/output_kind.h"

namespace gyrocal {

// canonical name -> the log's header name, with a '-' before the source
// name negating that column (a gyro or table counting the other way).
struct ColumnMapping {
  std::string canonical, source;
  bool negate = false;
};
// "time_ms=Timestamp [ms],rate_deg_s=-Gyro Z [deg/s]". Throws Error for an
// entry without '=' or a canonical name gyrocal does not know.
std::vector<ColumnMapping> ParseColumnMap(const std::string& text);

// The field delimiter of a header line: ',', ';' or tab, whichever it holds
// most of, else runs of spaces (' ').
char DetectDelimiter(const std::string& header_line);

// One row in canonical units: time in s, the output in its kind's unit,
// temperature in degC, the measured table rate in deg/s (from the encoder
// angle when the log has one), NaN where the log has no such column.
struct RawSample {
  double time_s = 0, output = 0, temp_C = 0, table_rate_deg_s = 0;
  int64_t line = 0;
};

struct RawLog {
  std::string path;
  char delimiter = ',';
  OutputKind output_kind = OutputKind::kRateDegS;
  bool has_temp = false, has_table_rate = false, has_station = false;
  double sample_interval_s = 1.0;  // the median step between rows
  std::vector<RawSample> samples;
  std::vector<std::string> stations;  // per sample, when the log has a station column
};

// Reads path. delimiter: 0 to detect it from the header line. Throws Error
// naming the file and line: a column the mapping or the canonical names
// need but the header lacks (listing the columns found and the delimiter
// used), a field that is not a finite number, time not increasing.
RawLog ReadRawLog(const std::string& path, const std::vector<ColumnMapping>& mapping, char delimiter);

}  // namespace gyrocal
