// raw_log.h: a lab's own log (a rate-table controller's or a DAQ's), read
// as it is: its delimiter, header names, time unit and sign conventions,
// mapped once to gyrocal's canonical columns (docs/formats.md, "Importing").
//
// Logs are streamed: RawLogReader holds a few thousand rows at a time, and
// ScanRawLog keeps one summary per short block of rows, so a 10 M-row log
// is imported in bounded memory (two passes: scan, then write).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "calib/output_kind.h"

namespace gyrocal {

// canonical name -> the log's header name, with a '-' before the source
// name negating that column (a gyro or table counting the other way).
struct ColumnMapping {
  std::string canonical, source;
  bool negate = false;
  // An analog or count column (--scale): canonical = (source - zero) /
  // per_unit, per_unit the source's units per canonical unit.
  double per_unit = 1.0, zero = 0.0;
  std::string scale_text;  // as the user wrote it ("rate=10:mV/(deg/s)"); empty: none
  double scale_value = 0.0;  // the written scale factor (10) in scale_unit
  std::string scale_unit;    // "mV/(deg/s)"
};
// "time_ms=Timestamp [ms],rate_deg_s=-Gyro Z [deg/s]". Throws Error for an
// entry without '=' or a canonical name gyrocal does not know.
std::vector<ColumnMapping> ParseColumnMap(const std::string& text);

// Applies --scale texts "KEY=K:UNIT[:ZERO]" to the mapping. KEY is rate (the
// output column) or temp; UNIT is the source's unit over the canonical
// quantity's (mV/(deg/s), counts/(rad/s), LSB/(deg/h), mV/degC), and ZERO the
// source's reading at zero input (an offset, counts at rest). The column
// must be mapped in --columns. Throws Error for any other text.
void ApplyScales(const std::vector<std::string>& texts, std::vector<ColumnMapping>* mapping);
// Whether the mapping rescales a column (the fields cannot be copied as written).
bool HasScale(const std::vector<ColumnMapping>& mapping);

// How a log writes its text: the field delimiter, the decimal mark and the
// lines before the header.
struct LogSyntax {
  LogSyntax(char delimiter_char = 0) : delimiter(delimiter_char) {}  // NOLINT: a delimiter alone is a syntax
  char delimiter = 0;   // 0: detect it from the header line
  char decimal = '.';   // ',' for a decimal comma (the delimiter then not ',')
  int skip_lines = -1;  // lines before the header (-1: find the header: the first
                        // line of names followed by rows of numbers, as many fields)
  bool Plain() const { return decimal == '.'; }
};

// The command line's --delimiter (auto, ',', ';', tab, space), --decimal
// ('.' or ',') and --skip-lines (-1: find the header); Error otherwise.
LogSyntax ParseLogSyntax(const std::string& delimiter, const std::string& decimal, int skip_lines);

// The 1-based line of path's header under syntax (skip_lines given, or
// found). Throws Error when there is none.
int64_t HeaderLine(const std::string& path, const LogSyntax& syntax);

// " (a decimal comma? give --decimal ,)" for a field that failed to read as
// a number and holds a comma under the decimal mark '.'; else empty.
std::string DecimalCommaHint(std::string_view field, char decimal);
// A triad's gyro column as the single gyro's ("rate_x_deg_s" -> "rate_deg_s");
// any other name as it is.
std::string BaseOutputColumn(const std::string& column);

// The field delimiter of a header line: ',', ';' or tab, whichever it holds
// most of, else runs of spaces (' ').
char DetectDelimiter(const std::string& header_line);

// Whose outputs a log holds: one gyro's (rate_deg_s, dtheta_deg, pulses,
// ...), or a triad's three rates (rate_x_<unit>, rate_y_<unit>,
// rate_z_<unit>; no table column, no chamber's thermometer).
enum class LogGyros { kOne, kTriad };

// One row in canonical units: time in s, the output in its kind's unit,
// temperature in degC, the measured table rate in deg/s (from the encoder
// angle when the log has one), 0 where the log has no such column.
struct RawSample {
  double time_s = 0, output = 0, temp_C = 0, table_rate_deg_s = 0;
  double temp_chamber_C = 0;  // the chamber's thermometer beside the gyro's (0 without one)
  double output_y = 0, output_z = 0;  // a triad's gyros y and z (output is gyro x's); 0 for one gyro
  int64_t line = 0;
  int64_t offset = 0;  // of the row's line in the file, bytes
};

// A field as the log wrote it; negate: the mapping negates that column.
struct FieldText {
  std::string_view text;  // empty: not in the log
  bool negate = false;
};
// Writes the field at out (room for its size + 1), negated where asked
// ("-2.5" <-> "2.5", "+1" -> "-1"); returns the end.
char* WriteField(const FieldText& f, char* out);

// A row's fields as the log wrote them, for copying them out without
// reformatting. Valid until the reader's next call of Next.
struct RawTexts {
  FieldText time;  // in the log's own unit
  FieldText output, temp_C, table_rate_deg_s;  // table_rate_deg_s empty with an encoder angle
  std::string_view station;
  FieldText temp_chamber_C;
};

// What a reader parses: every column's value, or none but the encoder angle
// and the time (for the angle's rate), with the fields as texts. kTexts
// checks nothing else: read a log with kValues first.
enum class RawRead { kValues, kTexts };

// Streams a log's rows: the one reader of every lab log, a single gyro's
// and a triad's. Throws Error naming the file and line: a column the
// mapping or the canonical names need but the header lacks (listing the
// columns found and the delimiter used), a row without a field for one, a
// field that is not a finite number, time not increasing. Blank lines
// (a CRLF file's too) and '#' comments are skipped anywhere; a UTF-8 byte
// order mark before the header is dropped; blanks, quotes and a '\r'
// around a field are trimmed.
class RawLogReader {
 public:
  // delimiter: 0 to detect it from the header line. A mapped time column
  // comes before one under a canonical name (--columns time_ms=time_s reads
  // a column named time_s as milliseconds).
  RawLogReader(std::string path, const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax,
               RawRead read = RawRead::kValues, LogGyros gyros = LogGyros::kOne);
  // A reader of the same log's rows from byte `offset` (a line start) on,
  // as `whole` reads them (header, layout, sample interval), its lines
  // counted from there: for reading a long log in two halves at once. Not
  // for a log with an encoder angle (its rate needs the rows around).
  RawLogReader(const RawLogReader& whole, int64_t offset);
  ~RawLogReader();
  RawLogReader(const RawLogReader&) = delete;
  RawLogReader& operator=(const RawLogReader&) = delete;

  // The next row; false at the end. texts, when given: the station column
  // always, the other fields with RawRead::kTexts.
  bool Next(RawSample* sample, RawTexts* texts = nullptr);
  // Reads no line starting at or past byte `offset`.
  void StopAt(int64_t offset);
  // Goes on with the data rows of bytes [begin, end) (begin a line start);
  // lines count from there. Only for a reader made from a whole one.
  void Restart(int64_t begin, int64_t end);
  int64_t lines() const;        // the file's lines read so far
  int64_t next_offset() const;  // the byte offset of the next line

  const std::string& path() const { return path_; }
  char delimiter() const { return delimiter_; }
  int64_t header_line() const;  // 1-based
  OutputKind output_kind() const;
  bool has_temp() const;
  bool has_chamber_temp() const;  // temp_chamber_C, the chamber's thermometer
  bool has_table_rate() const;  // a table rate or an encoder angle
  bool has_station() const;
  bool has_encoder_angle() const;  // the table rate comes from an angle
  double time_per_s() const;       // the time column's unit: 1, 1e3 (ms), 1e6 (us) or 1e9 (ns)
  // The log's own names of the time column and of the output column (of
  // gyro 0, 1 or 2 of a triad: x, y, z).
  const std::string& time_source() const;
  const std::string& output_source(int gyro = 0) const;
  int time_decimals() const;       // log10 of it
  // The median step between the first few thousand rows: the DAQ's sample
  // interval (drops and jitter aside).
  double sample_interval_s() const { return interval_s_; }
  double bytes_per_row() const { return bytes_per_row_; }  // of those rows

 private:
  struct Impl;
  bool ReadRow();
  bool NextRowText(std::string_view* text);
  bool FastNext(RawSample* sample);
  void Prefill();
  void Parse(std::string_view text, RawSample* s, double* unwrapped_deg);
  std::string path_;
  RawRead read_;
  char delimiter_ = ',';
  double interval_s_ = 1.0, bytes_per_row_ = 64;
  std::unique_ptr<Impl> impl_;
};

// A short run of consecutive rows, summed: what segmentation, the summary
// and the plot need, without the rows.
struct LogBlock {
  double t_first_s = 0, t_last_s = 0;
  int64_t samples = 0;
  int64_t missing_inside = 0, missing_before = 0;  // dropped samples within / in the step into it
  double sum_output = 0, sum_table_rate_deg_s = 0, sum_temp_C = 0;
  int station_name = -1;  // into RawLog::station_names (a log with a station column)
  int64_t first_line = 0;
  int64_t first_row = 0;     // data rows before it in the log
  int64_t first_offset = 0;  // of its first row's line, bytes
};

struct RawLog {
  std::string path;
  char delimiter = ',';
  int64_t header_line = 1;  // 1-based: the lines before it are a preamble or comments
  OutputKind output_kind = OutputKind::kRateDegS;
  bool has_temp = false, has_table_rate = false, has_station = false;
  bool has_chamber_temp = false;  // temp_chamber_C
  bool has_encoder_angle = false;  // the table rate comes from an angle
  double sample_interval_s = 1.0;
  int64_t rows = 0;
  int64_t bytes = 0;  // the file's size
  std::vector<LogBlock> blocks;  // in time order; a block never spans two station names
  std::vector<std::string> station_names;
};

// Reads path once into blocks of about 0.05 s (longer for very long logs:
// at most about 2e5 blocks). A log over two_threads_from_bytes (and without
// an encoder angle) is read as two halves at once. Throws as RawLogReader
// does, and for a log without data rows.
RawLog ScanRawLog(const std::string& path, const std::vector<ColumnMapping>& mapping, const LogSyntax& syntax,
                  int64_t two_threads_from_bytes = int64_t{64} << 20);

}  // namespace gyrocal
